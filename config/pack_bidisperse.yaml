# The paper's bi-disperse glass beads (Tong, Catalano & Chareyre 2012, Section 2.2): fine
# 0.50-0.63 mm and coarse 2.80-3.15 mm diameters mixed at a fine mass ratio M = 0.3, packed by
# growth and lubrication to a porosity of 0.33 under 10 kPa (growth alone ends at 0.339 here:
# the friction decrease of the paper's Fig. 7 takes it from there).
#
#   pore2field pack config/pack_bidisperse.yaml -o bidisperse.h5
#   pore2field perm bidisperse.h5
#   /usr/bin/python3 scripts/plot_pack_history.py bidisperse.h5 history.png   # the paper's Fig. 7
#
# Every key: docs/config.md.

psd:
  kind: bidisperse
  fine_mass_ratio: 0.3          # M = m_fine / (m_fine + m_coarse)
  fine_diameter_min: 0.50 mm
  fine_diameter_max: 0.63 mm
  coarse_diameter_min: 2.80 mm
  coarse_diameter_max: 3.15 mm

cloud:
  n: 10000                      # the paper uses 5 000 to 200 000 (50 000 for its main results)
  porosity: 0.7
  aspect: [1, 1, 1]
  seed: 1

material:
  density: 2500 kg/m^3
  young_modulus: 10 MPa         # sigma / E = 1e-3: overlaps ~0.1 % of the radius
  stiffness_ratio: 0.5
  friction_angle: 30 deg        # initial friction of the growth stage, restored at the end

dem:
  damping: 0.2                  # Cundall local damping
  time_step_safety: 0.5

pack:
  target_porosity: 0.33
  target_stress: 10 kPa
  friction_factor: 0.95         # tan(phi) x 0.95 per lubrication step
  lubrication_interval: 300

output:
  directory: p2f_out
  name: bidisperse
  write_text: true
