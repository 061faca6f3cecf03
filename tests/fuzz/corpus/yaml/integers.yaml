cloud:
  n: 99999999999999999999
  seed: -1
  aspect: [1, 2]
