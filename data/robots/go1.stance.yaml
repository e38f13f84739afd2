# Stance of the Unitree Go1 for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is Unitree's go1_description (BSD-3-Clause, LICENSE.go1).
urdf: go1.urdf
# Legs and feet as the URDF names them (foothold would find the same four leaf links).
feet: {LF: FL_foot, RF: FR_foot, LB: RL_foot, RB: RR_foot}
# hip, thigh, calf [deg]: thighs 51.6 deg forward, calves folded back (knees point backward).
nominal_joints_deg: [0.0, 51.5662, -103.1324]
# The crawl gait and the simulated servos (docs/SIMULATION.md, "The gait keys"). Go1 is 13.1 kg
# with its trunk 0.285 m up: lengths are about the paper robot's times 0.46 (its body height
# over 0.62 m), forces its weight's share; the servo gain keeps the stance sag of the paper's
# robot; each joint's torque limit is its URDF effort limit (23.7 N m for the hip and thigh
# motors, 35.55 N m for the knee), as no max_torque key is given.
gait:
  stride: 0.09
  swing_height: 0.03
  min_swing_height: 0.01
  stability_margin: 0.02
  max_raise: 0.045
  touchdown_force: 5
  servo_kp: 1000
  servo_damping: 10
  armature: 0.0012
