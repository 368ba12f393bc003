# Franka Panda on the Robotnik RB-Kairos omnidirectional base (arm base 0.5076 m above the floor,
# [MT] rbkairos_panda_hand.urdf) throwing the ball. The base adds two DoFs (x, y) after the arm
# joints; the hedgehog places the base from the throwing triangle (D4.5 section 2.2).
robot:
  urdf: @SRC@/robots/rbkairos_panda/rbkairos_panda.urdf
  limits: @SRC@/robots/rbkairos_panda/rbkairos_panda.limits.yaml
object: @SRC@/objects/ball.yaml
air:
  density: 1.204
mounting_surface:           # the base's chassis: top plate 0.675 x 0.538 m at the arm base ([MT], calc)
  type: box                 # attached to the arm base: it moves with the mobile base
  center: [0.0, 0.0, -0.25]
  size: [0.675, 0.538, 0.5]
  clearance: 0.02
target_box:
  size: [0.33, 0.23]
  depth: 0.15
  default_target: [1.8, 0.5, -0.3]  # box on the floor (0.2 m tall rim below the arm base's 0.5 m)
plugins:
  flight: {alias: flight/gravity}
  feasibility:
    - {alias: feasibility/hedgehog}
    - alias: feasibility/fcl
      params:
        # link1 and link3 sit either side of joint 2; their franka_ros capsules (fact sheet
        # section 3) come within the 1 cm self-margin with the shoulder swung, although joint 2's
        # housing lies between them, so that pair is not checked.
        allowed_pairs: [[panda_link1, panda_link3]]
  trajectory: {alias: trajectory/jerk_limited}
  effector: {alias: effector/finger}
