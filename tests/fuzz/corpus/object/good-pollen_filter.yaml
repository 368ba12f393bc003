# Pollen filter of the D4.5 deliverable (UNIPI pneumatic hand-tool throws):
# < 50 g (we use 50 g), 150 x 100 x 45 mm (D4.5; not verified, see the fact sheet section 6).
name: pollen_filter
shape: box
mass: 0.050                     # kg, upper bound given in D4.5
size: [0.150, 0.100, 0.045]     # m, object-frame x, y, z extents [D4.5]
drag_coefficient: 1.05          # flat box face-on (fact sheet section 6, assumed)
# Face area range 4.5e-3 .. 1.5e-2 m^2 (fact sheet); largest face 0.150 * 0.100 (calc).
reference_area: 1.5e-2
# Held by a suction cup on its large (150 x 100) face. Assumption: the cup's contact point is the
# tool frame origin and the cup pulls along tool +z, so the object's centre is half its
# thickness (45 mm / 2) further along tool z; object axes parallel to the tool axes.
grasp:
  xyz: [0.0, 0.0, 0.0225]
  rpy: [0.0, 0.0, 0.0]
# D4.5's 40-140 ms window (measured for the finger gripper) is used for every object.
release_delay: {nominal: 0.09, min: 0.04, max: 0.14}
