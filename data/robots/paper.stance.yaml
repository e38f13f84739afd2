# Stance of the paper's robot (written by foothold, PaperStance; docs/ROBOT.md).
urdf: paper.urdf
body_height: 0.62  # m (Section 6.2)
# The default stance's joint angles alpha, beta, gamma [deg] (DefaultStanceIk).
nominal_joints_deg:
  LF: [-11.398763068757932, 50.37007786512185, 110.52319403262969]
  RF: [-11.398763068757932, 53.45749981998726, 110.4283484764378]
  LB: [-11.398763068757932, 50.37007786512185, 110.52319403262969]
  RB: [-11.398763068757932, 53.45749981998726, 110.4283484764378]
# The default footholds of Eq. 4 (Table 6) in the body frame [m].
default_feet:
  LF: [0.48, 0.3]
  RF: [0.51, -0.3]
  LB: [-0.48, 0.3]
  RB: [-0.51, -0.3]
