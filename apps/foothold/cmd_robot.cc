// foothold robot: what was read of a robot (docs/ROBOT.md, "What was read"), and a stance
// proposal to edit for a URDF that has none (--stance-out).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/robot_summary.h"
#include "foothold/robot/stance_proposal.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold::cli {
namespace {

struct RobotOptions {
  std::string robot, stance_out;
  bool json = false;
};

// The URDF's path as the stance file at `stance_path` names it: relative to the stance file's
// folder when both lie on one file system tree, else absolute.
std::string UrdfReference(const std::string& urdf_path, const std::string& stance_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path urdf = fs::absolute(urdf_path, ec);
  const fs::path folder = fs::absolute(stance_path, ec).parent_path();
  const fs::path relative = fs::proximate(urdf, folder, ec);
  return ec ? urdf.string() : relative.string();
}

void WriteStance(const RobotModel& model, const std::string& path) {
  const UrdfRobot* urdf = model.kinematics->Urdf();
  if (urdf == nullptr) {
    throw UsageError(
        "--stance-out: the paper's robot has no stance to propose (write its URDF and stance "
        "file with `foothold urdf`)");
  }
  const std::string text = StanceFileText(*urdf, UrdfReference(urdf->urdf_path, path));
  WriteFileAtomically(
      path, [&](std::ostream& os) { os << text; }, /*binary=*/false);
}

std::function<int()> SetupRobot(CLI::App& app) {
  auto o = std::make_shared<RobotOptions>();
  app.add_option("robot", o->robot, kRobotOptionHelp)->required()->check(NonEmptyValue());
  app.add_option("--stance-out", o->stance_out,
                 "write the robot's stance as a stance file (.stance.yaml) to edit: the proposed "
                 "one for a URDF without a stance file (docs/ROBOT.md); default: none written")
      ->check(NonEmptyValue());
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const RobotModel model = RobotFromOption(o->robot, MissingStance::kPropose);
    if (!o->stance_out.empty()) WriteStance(model, o->stance_out);
    if (o->json) {
      nlohmann::ordered_json j = RobotSummaryJson(model);
      if (!o->stance_out.empty()) j["stance_out"] = o->stance_out;
      PrintJson(j);
    } else {
      std::cout << RobotSummaryText(model);
      if (!o->stance_out.empty()) std::cout << "stance written to " << o->stance_out << "\n";
    }
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("robot", "what was read of a robot (legs, joints, limits, shapes, mass, stance)",
                 14, SetupRobot);

}  // namespace foothold::cli
