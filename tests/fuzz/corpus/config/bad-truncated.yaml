# Default setup: Franka Panda on a table throwing the 3D-printed ball (DARKO D4.5, Table 1) into a
# 33 x 23 cm box. Paths are relative to this file. Units: SI; angles in radians unless *_deg.
robot:
  urdf: @SRC@/robots/panda/panda.urdf
  limits: @SRC@/robots/panda/panda.limits.yaml
object: @SRC@/objects/ball.yaml
air:
  density: 1.204            # kg/m^3, 20 C, 1 atm (fact sheet section 6)
mounting_surface:             # the table the arm stands on; the target box is on the floor beside it
  type: box
  center: [0.0, 0.0, -0.4]  # m, arm base frame: top face at z = 0
  size: [0.6, 0.6, 0.8]     # m
  clearance: 0.02           # links and object keep 2 cm away from it (m)
target_box:
  size: [0.33, 0.23]  