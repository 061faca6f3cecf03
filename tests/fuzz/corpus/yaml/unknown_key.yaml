psd:
  kind: monodisperse
  diamter: 1 mm
