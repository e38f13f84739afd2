# Stance of the ANYbotics ANYmal C for foothold (docs/ROBOT.md, "The stance file").
# The URDF beside it is ANYbotics' anymal_c_simple_description (BSD-3-Clause, LICENSE.anymal_c).
urdf: anymal_c.urdf
feet: {LF: LF_FOOT, RF: RF_FOOT, LB: LH_FOOT, RB: RH_FOOT}
# HAA, HFE, KFE [deg]: the stance foothold proposes from the URDF alone (`foothold robot
# anymal_c.urdf --stance-out`, docs/ROBOT.md "A stance from the URDF alone"): each foot under its
# HFE joint at 80 % of the leg's longest reach (0.49 of 0.6125 m), knees towards each other.
# ANYmal's usual standing configuration (HFE +-0.4 rad, KFE -+0.8 rad) stands at 90 % of the
# reach: over the walk's step the trunk rises with the front feet, the hind legs straighten and
# their feet strike the floor when they swing (docs/SIMULATION.md, "Robots from a URDF").
nominal_joints_deg:
  LF: [0.0, 39.9641, -58.3696]
  RF: [0.0, 39.9641, -58.3696]
  LB: [0.0, -39.9641, 58.3696]
  RB: [0.0, -39.9641, 58.3696]
# The crawl gait and the simulated servos (docs/SIMULATION.md, "The gait keys") are left to their
# rule: every length the paper robot's times L = 0.52 / 0.62 m (this stance's body height over
# the paper's), every force its times M = 52.1 / 116.2 kg, and each joint's torque limit its
# URDF effort limit (80 N m). A `gait:` mapping here would replace the value of each key it names.
