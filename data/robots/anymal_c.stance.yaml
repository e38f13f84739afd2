# Stance of the ANYbotics ANYmal C for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is ANYbotics' anymal_c_simple_description (BSD-3-Clause, LICENSE.anymal_c).
urdf: anymal_c.urdf
feet: {LF: LF_FOOT, RF: RF_FOOT, LB: LH_FOOT, RB: RH_FOOT}
# HAA, HFE, KFE [deg]: the "X" stance, front knees pointing backward and hind knees forward.
nominal_joints_deg:
  LF: [0.0, 30.0, -60.0]
  RF: [0.0, 30.0, -60.0]
  LB: [0.0, -30.0, 60.0]
  RB: [0.0, -30.0, 60.0]
