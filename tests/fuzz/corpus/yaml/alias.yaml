base: &b {n: 5}
cloud: *b
