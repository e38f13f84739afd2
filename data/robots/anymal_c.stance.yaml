# Stance of the ANYbotics ANYmal C for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is ANYbotics' anymal_c_simple_description (BSD-3-Clause, LICENSE.anymal_c).
urdf: anymal_c.urdf
feet: {LF: LF_FOOT, RF: RF_FOOT, LB: LH_FOOT, RB: RH_FOOT}
# HAA, HFE, KFE [deg]: ANYmal's usual standing configuration (HFE +-0.4 rad, KFE -+0.8 rad),
# front and hind knees bent towards each other.
nominal_joints_deg:
  LF: [0.0, 22.9183, -45.8366]
  RF: [0.0, 22.9183, -45.8366]
  LB: [0.0, -22.9183, 45.8366]
  RB: [0.0, -22.9183, 45.8366]
# The crawl gait and the simulated servos (docs/SIMULATION.md, "The gait keys"). ANYmal C is
# 52.1 kg with its trunk 0.549 m up: lengths are about the paper robot's times 0.89 (its body
# height over 0.62 m), forces its weight's share; the servo gain keeps the stance sag of the
# paper's robot; the torque limit is the URDF's effort limit of its actuators.
gait:
  stride: 0.18
  swing_height: 0.05
  min_swing_height: 0.02
  stability_margin: 0.045
  max_raise: 0.09
  touchdown_force: 20
  servo_kp: 8000
  servo_damping: 80
  armature: 0.005
  max_torque: 80
