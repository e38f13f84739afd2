# Stance of the Unitree Go1 for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is Unitree's go1_description (BSD-3-Clause, LICENSE.go1).
urdf: go1.urdf
# Legs and feet as the URDF names them (foothold would find the same four leaf links).
feet: {LF: FL_foot, RF: FR_foot, LB: RL_foot, RB: RR_foot}
# hip, thigh, calf [deg]: thighs 51.6 deg forward, calves folded back (knees point backward).
nominal_joints_deg: [0.0, 51.5662, -103.1324]
# The crawl gait and the simulated servos (docs/SIMULATION.md, "The gait keys") are left to their
# rule: every length the paper robot's times L = 0.285 / 0.62 m (this stance's body height over
# the paper's), every force its times M = 13.1 / 116.2 kg, and each joint's torque limit its URDF
# effort limit (23.7 N m for the hip and thigh motors, 35.55 N m for the knee). A `gait:` mapping
# here would replace the value of each key it names.
