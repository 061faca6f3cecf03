psd:
  kind: sieve
  sieve_diameters: [0.5 mm, 1 mm, 2 mm, 4 mm]
  sieve_passing: [0, 0.2, 0.7, 1]
cloud: {n: 10, porosity: 0.6, aspect: [1, 2, 3], seed: 7}
output:
  directory: "out"
  name: x
  write_text: false
