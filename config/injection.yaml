# Injection through a face, then at a point: a sample of 1000 glass beads of 1 mm under 10 kPa on
# its top wall, with 2 kPa of fluid pressure imposed on the bottom face and 0 on the top (the
# grains feel the upward drag while the flow establishes); then 1e-8 m^3/s injected at the centre
# with the top drained. Time series of the face flows and wall stresses in
# p2f_out/injection_inject.csv and p2f_out/injection_point.csv (with the pressure at the source);
# pressures and fluid forces in p2f_out/injection.xdmf.
#
#   pore2field run config/injection.yaml
#
# Every key: docs/config.md.

psd:
  kind: monodisperse
  diameter: 1 mm

cloud:
  n: 1000
  porosity: 0.7
  aspect: [1, 1, 1.5]
  seed: 5

pack:
  target_porosity: 0.42
  target_stress: 10 kPa

flow:
  viscosity: 0.1 Pa*s

stages:
  pack:
    kind: pack
  load:
    kind: settle
    walls:
      z_max: {mode: stress, target_stress: 10 kPa}
  inject:
    kind: flow
    walls:
      z_max: {mode: stress, target_stress: 10 kPa}
    pressure:
      z_min: 2 kPa
      z_max: 0 Pa
    duration: 5 ms
    record_interval: 20
    output_interval: 1000
  point:                      # then a point source at the centre, drained top
    kind: flow
    walls:
      z_max: {mode: stress, target_stress: 10 kPa}
    pressure:
      z_max: 0 Pa
    injection:
      position: [0.5, 0.5, 0.5]
      rate: 1e-8 m^3/s
    duration: 3 ms
    record_interval: 20

output:
  directory: p2f_out
  name: injection
  write_text: false
