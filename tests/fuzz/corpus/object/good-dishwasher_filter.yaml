# Dishwasher filter of the D4.5 deliverable (UNIPI pneumatic hand-tool throws):
# 140 g, 170 x 100 x 100 mm (D4.5; not verified, see the fact sheet section 6).
name: dishwasher_filter
shape: box
mass: 0.140                     # kg [D4.5]
size: [0.170, 0.100, 0.100]     # m, object-frame x, y, z extents [D4.5]
drag_coefficient: 1.05          # box face-on (fact sheet section 6, assumed)
# Face area range 1.0e-2 .. 1.7e-2 m^2 (fact sheet); largest face 0.170 * 0.100 (calc).
reference_area: 1.7e-2
# Held by a suction cup on a 170 x 100 face (the Franka Hand's 80 mm stroke cannot span 100 mm).
# Assumption: cup contact at the tool frame origin, object centre 50 mm further along tool +z,
# object axes parallel to the tool axes.
grasp:
  xyz: [0.0, 0.0, 0.050]
  rpy: [0.0, 0.0, 0.0]
# D4.5's 40-140 ms window (measured for the finger gripper) is used for every object.
release_delay: {nominal: 0.09, min: 0.04, max: 0.14}
