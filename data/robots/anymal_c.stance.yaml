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
