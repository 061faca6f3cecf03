psd:
  kind: [monodisperse
