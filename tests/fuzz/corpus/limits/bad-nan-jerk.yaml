# Limits of the Franka Emika Panda that its URDF does not carry (read by throwkit::load_robot_model).
# Sources: [FD] Franka docs "Robot and interface specifications" (Panda tables), as collected in
# the project fact sheet (/work/shared/facts/robot_object_facts.md, section 1).
# Position and velocity limits come from the URDF <limit> elements (also [FD]).
# Optional per-joint overrides: position_min, position_max, velocity (lists, one per joint).

# Release (tool) frame: TCP between the finger pads, hand z +0.1034 [FR tcp_xyz].
tool_link: panda_tcp
# Flange: link-7 z +0.107 [FD].
flange_link: panda_link8

# rad/s^2, [FD]
acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
# rad/s^3, [FD]
jerk: [.nan, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]
# N m, [FD]; confirms the URDF effort values. (Torque rate limit 1000 N m/s per joint [FD] is
# not modelled here.)
torque: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]

# Tool translational limits, [FD] (current values; an older [FD] version listed 1.87 m/s and
# 14.3 m/s^2). Rotational limits [FD], not modelled: 2.5 rad/s, 25 rad/s^2, 12500 rad/s^3.
# libfranka enforces slightly less (1.660 m/s effective [LF], calc in the fact sheet).
cartesian:
  max_speed: 1.7          # m/s
  max_acceleration: 13.0  # m/s^2
  max_jerk: 6500.0        # m/s^3

gravity: [0.0, 0.0, -9.81]  # m/s^2 in the arm base frame
