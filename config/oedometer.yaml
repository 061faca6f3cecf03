# Oedometric consolidation (Terzaghi): a column of 1000 glass beads of 1 mm, packed to a
# porosity of 0.42, settled dry under 10 kPa on the top wall, then loaded by 10 kPa more with
# the fluid drained through the top wall (p = 0) and impermeable elsewhere. With `reference`
# the stage also measures the sample's own oedometric modulus (the same load step, dry) and
# its permeability, and compares settlement and pore pressures with Terzaghi's solution
# (c_v = K M / mu). Writes p2f_out/oedometer_consolidate.csv (plot: scripts/plot_terzaghi.py).
#
#   pore2field run config/oedometer.yaml      # about 20 s on 2 cores
#
# A viscous fluid (0.5 Pa s) makes the consolidation (~0.03 s) long against the sample's
# inertial time (~3e-4 s): with water the fluid would drain within a few elastic wave transits
# and inertia, not Darcy flow, would set the settlement curve. Every key: docs/config.md.

psd:
  kind: monodisperse
  diameter: 1 mm

cloud:
  n: 1000
  porosity: 0.7
  aspect: [1, 1, 2.5]         # a column: the drainage path is its height
  seed: 21

material:
  density: 2500 kg/m^3
  young_modulus: 10 MPa
  stiffness_ratio: 0.5
  friction_angle: 30 deg

pack:
  target_porosity: 0.42
  target_stress: 10 kPa

flow:
  viscosity: 0.5 Pa*s

coupling:
  bulk_modulus: 0 Pa          # incompressible
  remesh_displacement: 0.05   # remesh when a sphere moved 5 % of the smallest radius
  threads: 2                  # contact forces beside the pressure solve (same bits as 1)

stages:
  pack:
    kind: pack
  consolidate:
    kind: consolidation
    walls:
      z_max: {mode: stress, target_stress: 10 kPa}   # settled dry at 10 kPa first
    pressure:
      z_max: 0 Pa               # drained top; the other faces are impermeable
    load: 10 kPa                # the step applied at t = 0
    duration: 50 ms             # T = c_v t / H^2 ~ 1.5
    record_interval: 50
    layers: 8
    reference: true

output:
  directory: p2f_out
  name: oedometer
  write_text: false
