# 3D-printed ball of the DARKO D4.5 deliverable (EPFL finger-gripper throws):
# 100 g, diameter 60 mm (D4.5; not verified against a paper, see the fact sheet section 6).
name: ball
shape: sphere
mass: -0.1               # kg [D4.5]
size: 0.060               # diameter, m [D4.5]
drag_coefficient: 0.47    # smooth sphere, Re ~ 1e4 (fact sheet section 6, assumed)
reference_area: 2.827e-3  # m^2, pi * 0.03^2 (calc)
# Object centre in the tool frame (panda_tcp, between the finger pads): the ball's centre sits at
# the TCP.
grasp:
  xyz: [0.0, 0.0, 0.0]
  rpy: [0.0, 0.0, 0.0]
# Finger opening delay, 40-140 ms [D4.5, unverified]; nominal = midpoint.
release_delay: {nominal: 0.09, min: 0.04, max: 0.14}
