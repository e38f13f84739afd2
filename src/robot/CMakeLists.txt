# The robot: the paper's kinematics (Eq. 1) and robots read from a URDF (urdfdom) with their
# legs' inverse kinematics (closed form, or orocos-kdl's numeric solver).
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
foothold_add_library(robot
  SOURCES robot_model.cc kinematics.cc default_footholds.cc serial_leg.cc urdf_robot.cc
          leg_shapes.cc paper_urdf.cc eq1_legs.cc urdf_legs.cc stance_proposal.cc
          robot_summary.cc
  DEPS foothold::base Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE_DEPS PkgConfig::URDFDOM PkgConfig::OROCOS_KDL PkgConfig::TINYXML)
# The shipped robots (`--robot go1`): share/foothold/robots found at run time (shipped_data.h);
# the source tree's data/robots for the build tree's programs.
set(FOOTHOLD_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/data/robots")
target_compile_definitions(foothold_robot PRIVATE FOOTHOLD_ROBOTS_DIR="${FOOTHOLD_ROBOTS_DIR}")
install(DIRECTORY "${FOOTHOLD_ROBOTS_DIR}/" DESTINATION "${CMAKE_INSTALL_DATADIR}/foothold/robots")
foothold_add_test(robot_test
  SOURCES test/robot_model_test.cc test/kinematics_test.cc test/default_footholds_test.cc
          test/urdf_robot_test.cc test/leg_kinematics_test.cc test/stance_proposal_test.cc
  DEPS foothold::robot PkgConfig::TINYXML)
