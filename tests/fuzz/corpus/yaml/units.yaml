psd:
  diameter: 2.65 g/cm^3
  fine_mass_ratio: .inf
