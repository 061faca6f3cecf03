{psd: {kind: bidisperse, fine_mass_ratio: 0.3, diameter: 1e-3 m}}
