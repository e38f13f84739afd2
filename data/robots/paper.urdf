<?xml version="1.0"?>
<!-- The quadruped of Li et al., Sensors 2019 (Tables 1-3, Eq. 1), written by foothold
     (PaperUrdf). At every joint angle the origin of <LEG>_foot is the foot point of Eq. 1
     in the body frame of docs/ROBOT.md. -->
<robot name="paper">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="85"/>
      <inertia ixx="1.0490416666666664" ixy="0" ixz="0" iyy="7.284513883333335" iyz="0" izz="7.970888883333335"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0014 0.35 0.16"/></geometry>
    </collision>
  </link>
  <joint name="LF_alpha" type="revolute">
    <parent link="body"/>
    <child link="LF_hip"/>
    <origin xyz="0.5007 0.175 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.7442537716109339" upper="0.5418566649034116" effort="600" velocity="10"/>
  </joint>
  <link name="LF_hip">
    <inertial>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00222234" ixy="0" ixz="0" iyy="0.00222234" iyz="0" izz="0.002025"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0852"/></geometry>
    </collision>
  </link>
  <joint name="LF_beta" type="revolute">
    <parent link="LF_hip"/>
    <child link="LF_thigh"/>
    <origin xyz="0 0 -0.0852" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.2467179977326664" upper="2.099690431343746" effort="600" velocity="10"/>
  </joint>
  <link name="LF_thigh">
    <inertial>
      <origin xyz="-0.155 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0024500000000000004" ixy="0" ixz="0" iyy="0.033258333333333334" iyz="0" izz="0.033258333333333334"/>
    </inertial>
    <collision>
      <origin xyz="-0.155 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.31"/></geometry>
    </collision>
  </link>
  <joint name="LF_gamma" type="revolute">
    <parent link="LF_thigh"/>
    <child link="LF_shank"/>
    <origin xyz="-0.31 0 0" rpy="0 0 0"/>
    <axis xyz="-0 1 -0"/>
    <limit lower="1.4229791564557408" upper="3.154249781325256" effort="600" velocity="10"/>
  </joint>
  <link name="LF_shank">
    <inertial>
      <origin xyz="0.17785 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0005625000000000001" ixy="0" ixz="0" iyy="0.0192596235" iyz="0" izz="0.0192596235"/>
    </inertial>
    <collision>
      <origin xyz="0.17785 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.3557"/></geometry>
    </collision>
  </link>
  <joint name="LF_foot_fixed" type="fixed">
    <parent link="LF_shank"/>
    <child link="LF_foot"/>
    <origin xyz="0.3557 0 0" rpy="0 0 0"/>
  </joint>
  <link name="LF_foot">
    <collision>
      <origin xyz="-0.025507507108554785 0.005929085331794063 0.014636018182392758" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="RF_alpha" type="revolute">
    <parent link="body"/>
    <child link="RF_hip"/>
    <origin xyz="0.5007 -0.175 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.7442537716109339" upper="0.5418566649034116" effort="600" velocity="10"/>
  </joint>
  <link name="RF_hip">
    <inertial>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00222234" ixy="0" ixz="0" iyy="0.00222234" iyz="0" izz="0.002025"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0852"/></geometry>
    </collision>
  </link>
  <joint name="RF_beta" type="revolute">
    <parent link="RF_hip"/>
    <child link="RF_thigh"/>
    <origin xyz="0 0 -0.0852" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.2467179977326664" upper="2.099690431343746" effort="600" velocity="10"/>
  </joint>
  <link name="RF_thigh">
    <inertial>
      <origin xyz="-0.155 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0024500000000000004" ixy="0" ixz="0" iyy="0.033258333333333334" iyz="0" izz="0.033258333333333334"/>
    </inertial>
    <collision>
      <origin xyz="-0.155 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.31"/></geometry>
    </collision>
  </link>
  <joint name="RF_gamma" type="revolute">
    <parent link="RF_thigh"/>
    <child link="RF_shank"/>
    <origin xyz="-0.31 0 0" rpy="0 0 0"/>
    <axis xyz="-0 1 -0"/>
    <limit lower="1.4229791564557408" upper="3.154249781325256" effort="600" velocity="10"/>
  </joint>
  <link name="RF_shank">
    <inertial>
      <origin xyz="0.17785 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0005625000000000001" ixy="0" ixz="0" iyy="0.0192596235" iyz="0" izz="0.0192596235"/>
    </inertial>
    <collision>
      <origin xyz="0.17785 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.3557"/></geometry>
    </collision>
  </link>
  <joint name="RF_foot_fixed" type="fixed">
    <parent link="RF_shank"/>
    <child link="RF_foot"/>
    <origin xyz="0.3557 0 0" rpy="0 0 0"/>
  </joint>
  <link name="RF_foot">
    <collision>
      <origin xyz="-0.02465569246334424 -0.005929085331794063 0.01602943468377143" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="LB_alpha" type="revolute">
    <parent link="body"/>
    <child link="LB_hip"/>
    <origin xyz="-0.5007 0.175 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.7442537716109339" upper="0.5418566649034116" effort="600" velocity="10"/>
  </joint>
  <link name="LB_hip">
    <inertial>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00222234" ixy="0" ixz="0" iyy="0.00222234" iyz="0" izz="0.002025"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0852"/></geometry>
    </collision>
  </link>
  <joint name="LB_beta" type="revolute">
    <parent link="LB_hip"/>
    <child link="LB_thigh"/>
    <origin xyz="0 0 -0.0852" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2467179977326664" upper="2.099690431343746" effort="600" velocity="10"/>
  </joint>
  <link name="LB_thigh">
    <inertial>
      <origin xyz="0.155 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0024500000000000004" ixy="0" ixz="0" iyy="0.033258333333333334" iyz="0" izz="0.033258333333333334"/>
    </inertial>
    <collision>
      <origin xyz="0.155 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.31"/></geometry>
    </collision>
  </link>
  <joint name="LB_gamma" type="revolute">
    <parent link="LB_thigh"/>
    <child link="LB_shank"/>
    <origin xyz="0.31 0 0" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="1.4229791564557408" upper="3.154249781325256" effort="600" velocity="10"/>
  </joint>
  <link name="LB_shank">
    <inertial>
      <origin xyz="-0.17785 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0005625000000000001" ixy="0" ixz="0" iyy="0.0192596235" iyz="0" izz="0.0192596235"/>
    </inertial>
    <collision>
      <origin xyz="-0.17785 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.3557"/></geometry>
    </collision>
  </link>
  <joint name="LB_foot_fixed" type="fixed">
    <parent link="LB_shank"/>
    <child link="LB_foot"/>
    <origin xyz="-0.3557 0 0" rpy="0 0 0"/>
  </joint>
  <link name="LB_foot">
    <collision>
      <origin xyz="0.025507507108554785 0.005929085331794063 0.014636018182392758" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="RB_alpha" type="revolute">
    <parent link="body"/>
    <child link="RB_hip"/>
    <origin xyz="-0.5007 -0.175 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.7442537716109339" upper="0.5418566649034116" effort="600" velocity="10"/>
  </joint>
  <link name="RB_hip">
    <inertial>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00222234" ixy="0" ixz="0" iyy="0.00222234" iyz="0" izz="0.002025"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0426" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0852"/></geometry>
    </collision>
  </link>
  <joint name="RB_beta" type="revolute">
    <parent link="RB_hip"/>
    <child link="RB_thigh"/>
    <origin xyz="0 0 -0.0852" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2467179977326664" upper="2.099690431343746" effort="600" velocity="10"/>
  </joint>
  <link name="RB_thigh">
    <inertial>
      <origin xyz="0.155 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0024500000000000004" ixy="0" ixz="0" iyy="0.033258333333333334" iyz="0" izz="0.033258333333333334"/>
    </inertial>
    <collision>
      <origin xyz="0.155 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.31"/></geometry>
    </collision>
  </link>
  <joint name="RB_gamma" type="revolute">
    <parent link="RB_thigh"/>
    <child link="RB_shank"/>
    <origin xyz="0.31 0 0" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="1.4229791564557408" upper="3.154249781325256" effort="600" velocity="10"/>
  </joint>
  <link name="RB_shank">
    <inertial>
      <origin xyz="-0.17785 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0005625000000000001" ixy="0" ixz="0" iyy="0.0192596235" iyz="0" izz="0.0192596235"/>
    </inertial>
    <collision>
      <origin xyz="-0.17785 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.3557"/></geometry>
    </collision>
  </link>
  <joint name="RB_foot_fixed" type="fixed">
    <parent link="RB_shank"/>
    <child link="RB_foot"/>
    <origin xyz="-0.3557 0 0" rpy="0 0 0"/>
  </joint>
  <link name="RB_foot">
    <collision>
      <origin xyz="0.02465569246334424 -0.005929085331794063 0.01602943468377143" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
