# pore2field example scenario: 3000 spheres of the paper's bi-disperse mixture (M = 0.3),
# packed by growth and lubrication to a porosity of 0.34, then the permeameter along x, y, z.
# (This sample reaches 0.275-0.347 from growth at 30 deg and 0.361-0.367 from growth at 60 deg;
# a target outside is refused with what is reachable: docs/model.md section 2.)
#
#   pore2field validate config/permeameter.yaml             # check it
#   pore2field validate --resolved config/permeameter.yaml  # every setting, defaults filled in
#   pore2field run config/permeameter.yaml
#
# Every key, its unit, default and allowed range: docs/config.md. Quantities take units
# ("0.5 mm", "2.8e-3 m"); a plain number is in SI units.

psd:                          # particle size distribution
  kind: bidisperse            # monodisperse | bidisperse | sieve
  fine_mass_ratio: 0.3        # M = m_fine / (m_fine + m_coarse)
  fine_diameter_min: 0.50 mm  # fine class, uniform in diameter
  fine_diameter_max: 0.63 mm
  coarse_diameter_min: 2.80 mm  # coarse class
  coarse_diameter_max: 3.15 mm

cloud:                        # loose random cloud, the packer's starting point
  n: 3000                     # number of spheres
  porosity: 0.7               # in (0.5, 1)
  aspect: [1, 1, 1]           # box edge ratios x:y:z
  seed: 1                     # random generator seed

material:                     # glass beads, soft contacts (sigma / E = 1e-3 at 10 kPa)
  density: 2500 kg/m^3
  young_modulus: 10 MPa
  stiffness_ratio: 0.5        # K_t / K_n
  friction_angle: 30 deg      # the packer's initial friction, restored at the end

pack:                         # growth and lubrication (docs/model.md section 2)
  target_porosity: 0.34
  target_stress: 10 kPa       # mean stress held while the friction decreases

flow:                         # the pore fluid (docs/model.md sections 3-5)
  viscosity: 1 mPa*s          # water

permeameter:                  # pressure drop between the min and max faces of each axis
  axes: [0, 1, 2]             # x, y, z
  pressure_drop: 1 kPa

stages:                       # run in this order (docs/config.md, "stages")
  pack:
    kind: pack                # loose cloud, then growth and lubrication (sections above)
  measure:
    kind: permeameter         # steady flow on the packed sample

output:
  directory: p2f_out          # created when missing
  name: permeameter           # files p2f_out/permeameter.h5, .xdmf, _packing.h5, ...
  write_text: true            # also permeameter_packing.txt (x y z r per line)
