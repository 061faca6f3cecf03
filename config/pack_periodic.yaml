# A periodic cell of the paper's bi-disperse glass beads (M = 0.3, fine 0.50-0.63 mm, coarse
# 2.80-3.15 mm): packed by growth and lubrication with no walls (cloud.periodic), so the sample
# is one period of an infinite packing and `perm` gives its full permeability tensor, free of
# the wall layer a walled sample carries.
#
#   pore2field pack config/pack_periodic.yaml -o periodic.h5
#   pore2field perm periodic.h5 --tensor
#
# Every key: docs/config.md.

psd:
  kind: bidisperse
  fine_mass_ratio: 0.3
  fine_diameter_min: 0.50 mm
  fine_diameter_max: 0.63 mm
  coarse_diameter_min: 2.80 mm
  coarse_diameter_max: 3.15 mm

cloud:
  n: 5000                       # the cell must be over twice a coarse diameter: >= ~2 000 spheres here
  porosity: 0.7
  aspect: [1, 1, 1]             # a cube: CGAL's exact periodic triangulation (others: by translates)
  seed: 1
  periodic: [0, 1, 2]           # x, y and z

material:
  density: 2500 kg/m^3
  young_modulus: 10 MPa
  stiffness_ratio: 0.5
  friction_angle: 30 deg

dem:
  damping: 0.2
  time_step_safety: 0.5
  gravity: [0, 0, 0]            # none along a periodic axis

pack:
  target_porosity: 0.28         # growth alone ends at 0.310 without walls (0.35 with them); 0.29-0.30 lies in a collapse (refused)
  target_stress: 10 kPa
  friction_factor: 0.95
  lubrication_interval: 300

output:
  directory: p2f_out
  name: periodic
  write_text: true
