# Stance of the Unitree Go1 for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is Unitree's go1_description (BSD-3-Clause, LICENSE.go1).
urdf: go1.urdf
# Legs and feet as the URDF names them (foothold would find the same four leaf links).
feet: {LF: FL_foot, RF: FR_foot, LB: RL_foot, RB: RR_foot}
# hip, thigh, calf [deg]: thighs 51.6 deg forward, calves folded back (knees point backward).
nominal_joints_deg: [0.0, 51.5662, -103.1324]
