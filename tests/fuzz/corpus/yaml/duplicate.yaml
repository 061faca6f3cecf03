psd:
  diameter: 1 mm
  diameter: 2 mm
