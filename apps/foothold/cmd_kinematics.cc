// foothold fk / ik / footholds: leg kinematics (Eq. 1, Tables 1-3) and default footholds
// (Eq. 4-5, Table 6). Angles in degrees, lengths in metres; see docs/ROBOT.md for the frames.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/base/parse.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/paper_urdf.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold::cli {
namespace {

nlohmann::json JointsDeg(const JointAngles& q) {
  return nlohmann::json::array(
      {RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad), RadToDeg(q.gamma_rad)});
}

nlohmann::json Vec3(const Eigen::Vector3d& p) {
  return nlohmann::json::array({p.x(), p.y(), p.z()});
}

void AddRobotOption(CLI::App& app, std::string& robot_file) {
  app.add_option("--robot", robot_file, kRobotOptionHelp)->check(NonEmptyValue());
}

// ------------------------------------------------------------------------------------------- fk
struct FkOptions {
  std::string leg, joints, robot;
  bool json = false;
};

// The joints of `leg` by name, for messages: "alpha = 1.0, beta = ..." or the URDF's names.
std::string NamedJoints(const RobotModel& model, Leg leg, const JointAngles& q) {
  const auto names = JointNames(model, leg);
  const double deg[3] = {RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad), RadToDeg(q.gamma_rad)};
  std::string out;
  for (int k = 0; k < 3; ++k) out += (k ? ", " : "") + names[k] + " = " + FormatFixed(deg[k], 4);
  return out;
}

std::function<int()> SetupFk(CLI::App& app) {
  auto o = std::make_shared<FkOptions>();
  app.add_option("--leg", o->leg, "leg: " + JoinEnumNames(kLegNames))->required();
  app.add_option("--joints", o->joints,
                 "joint angles [deg] in the leg's joint order from the trunk: alpha,beta,gamma "
                 "(Table 2) for the paper's robot")
      ->required();
  AddRobotOption(app, o->robot);
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const Leg leg = ParseOptionValue([&] { return ParseLegOrThrow(o->leg, "--leg"); });
    const auto deg = ParseNumberList(o->joints, 3, "--joints");
    const RobotModel model = RobotFromOption(o->robot, MissingStance::kPropose);
    const JointAngles q = JointAngles::FromDegrees(deg[0], deg[1], deg[2]);
    const LegKinematics& legs = *model.kinematics;
    const Eigen::Vector3d p_B = FootLinkInBody(model, leg, q);
    const bool within = WithinLimits(model, leg, q);
    const auto names = JointNames(model, leg);
    if (o->json) {
      nlohmann::ordered_json j;
      j["leg"] = LegName(leg);
      if (legs.HasEq1HipFrames()) j["foot"] = Vec3(FootInHipEq1(model, q));
      j["within_limits"] = within;
      if (!within) j["limit_violations"] = DescribeLimitViolations(model, leg, q);
      j["joints_deg"] = {deg[0], deg[1], deg[2]};
      j["joint_names"] = {names[0], names[1], names[2]};
      j["foot_body"] = Vec3(p_B);
      if (!legs.FootLinkIsFootPoint()) j["foot_point_body"] = Vec3(FootInBody(model, leg, q));
      std::cout << j.dump(2) << std::endl;
      return 0;
    }
    if (legs.HasEq1HipFrames()) {
      const Eigen::Vector3d p_H = FootInHipEq1(model, q);
      std::cout << LegName(leg) << " foot, hip frame of Eq. 1 [m]: X = " << FormatFixed(p_H.x(), 6)
                << ", Y = " << FormatFixed(p_H.y(), 6) << ", Z = " << FormatFixed(p_H.z(), 6)
                << "\n";
    }
    std::cout << LegName(leg) << " " << legs.FootLinkName()
              << ", body frame [m]:     x = " << FormatFixed(p_B.x(), 6)
              << ", y = " << FormatFixed(p_B.y(), 6) << ", z = " << FormatFixed(p_B.z(), 6) << "\n";
    if (!within) {
      std::cout << "note: the joints are outside " << legs.LimitsName() << ": "
                << DescribeLimitViolations(model, leg, q) << "\n";
    }
    return 0;
  };
}

// ------------------------------------------------------------------------------------------- ik
struct IkOptions {
  std::string leg, foot, robot, frame;
  bool json = false;
};

std::function<int()> SetupIk(CLI::App& app) {
  auto o = std::make_shared<IkOptions>();
  app.add_option("--leg", o->leg, "leg: " + JoinEnumNames(kLegNames))->required();
  app.add_option("--foot", o->foot, "foot X,Y,Z in the frame of --frame [m]")->required();
  app.add_option("--frame", o->frame,
                 "frame of --foot: hip (the leg's hip frame of Eq. 1; the paper's robot only, its "
                 "default) or body (the body frame: a URDF's root link, its foot link's origin; a "
                 "URDF robot's default)")
      ->check(CLI::IsMember({"hip", "body"}));
  AddRobotOption(app, o->robot);
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer("Exit status 1 when the foot has no solution within the joint limits.");
  return [o]() {
    const Leg leg = ParseOptionValue([&] { return ParseLegOrThrow(o->leg, "--leg"); });
    const auto xyz = ParseNumberList(o->foot, 3, "--foot");
    const RobotModel model = RobotFromOption(o->robot, MissingStance::kPropose);
    const LegKinematics& legs = *model.kinematics;
    const std::string frame =
        o->frame.empty() ? (legs.HasEq1HipFrames() ? "hip" : "body") : o->frame;
    if (frame == "hip" && !legs.HasEq1HipFrames()) {
      throw UsageError("--frame hip: the hip frame is Eq. 1's; a URDF robot takes --frame body");
    }
    const Eigen::Vector3d p(xyz[0], xyz[1], xyz[2]);
    IkResult ik;
    Eigen::Vector3d p_B = p;
    if (frame == "hip") {
      ik = SolveLegIkHip(model, p);
      p_B = HipToBody(model, leg, p);
    } else {
      ik = FootLinkIkBody(model, leg, p);
    }
    if (o->json) {
      nlohmann::ordered_json j;
      j["leg"] = LegName(leg);
      j["reachable"] = ik.ok();
      if (ik.ok()) {
        j["joints_deg"] = JointsDeg(*ik.joints);
      } else {
        j["reason"] = ik.failure;
      }
      const auto names = JointNames(model, leg);
      j["joint_names"] = {names[0], names[1], names[2]};
      nlohmann::json all = nlohmann::json::array();
      for (const JointAngles& q : ik.all_solutions) {
        all.push_back(
            {{"joints_deg", JointsDeg(q)}, {"within_limits", WithinLimits(model, leg, q)}});
      }
      j["all_solutions"] = all;
      j["foot_body"] = Vec3(p_B);
      std::cout << j.dump(2) << std::endl;
      return ik.ok() ? 0 : 1;
    }
    if (!ik.ok()) {
      std::cerr << "foothold: ik: " << LegName(leg) << ": no solution: " << ik.failure << "\n";
      return 1;
    }
    std::cout << LegName(leg) << " joints [deg]: " << NamedJoints(model, leg, *ik.joints) << "\n";
    std::cout << "(" << ik.all_solutions.size() << " solutions, chosen the one within the limits "
              << legs.IkChoiceRule() << ")\n";
    return 0;
  };
}

// ------------------------------------------------------------------------------------ footholds
struct FootholdsOptions {
  std::string center, heading, resolution = "0.01", origin = "0,0", robot;
  bool json = false;
};

std::function<int()> SetupFootholds(CLI::App& app) {
  auto o = std::make_shared<FootholdsOptions>();
  app.add_option("--center", o->center, "body centre O_c X,Y in the map frame [m]")->required();
  app.add_option("--heading", o->heading, "walking direction D from +x, counter-clockwise [deg]")
      ->type_name("FLOAT")
      ->check(FiniteHeading())
      ->required();
  app.add_option("--resolution", o->resolution, "cell size of the grid [m]");
  app.add_option("--origin", o->origin, "grid origin X,Y: the map's minimum corner [m]");
  AddRobotOption(app, o->robot);
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const auto c = ParseNumberList(o->center, 2, "--center");
    const double heading_deg = ParseNumber(o->heading, "--heading");
    const double resolution = ParseNumber(o->resolution, "--resolution");
    if (!(resolution > 0.0)) {
      throw UsageError("--resolution: must be a positive cell size in metres, got '" +
                       o->resolution + "'");
    }
    const auto origin = ParseNumberList(o->origin, 2, "--origin");
    const RobotModel model = RobotFromOption(o->robot);
    const BodyPose2 pose{Eigen::Vector2d(c[0], c[1]), DegToRad(heading_deg)};
    GridGeometry grid;
    grid.origin = Eigen::Vector2d(origin[0], origin[1]);
    grid.resolution_m = resolution;
    const auto feet = DefaultFootholds(model, pose);
    nlohmann::ordered_json j;
    for (Leg leg : kAllLegs) {
      const Eigen::Vector2d& f = feet[LegIndex(leg)];
      const Eigen::Vector2d cells = (f - grid.origin) / resolution;
      if (!(std::abs(cells.x()) < 1e9 && std::abs(cells.y()) < 1e9)) {
        throw UsageError("--center " + o->center + ": the foothold of " +
                         std::string(LegName(leg)) + " lies more than 1e9 cells from --origin " +
                         o->origin + " at --resolution " + o->resolution +
                         "; give a centre nearer the origin or a coarser resolution");
      }
      const CellIndex cell = grid.UncheckedCellAt(f);  // docs/MAP_FORMAT.md, "The grid"
      if (o->json) {
        j[std::string(LegName(leg))] = {{"xy", {f.x(), f.y()}}, {"cell", {cell.i, cell.j}}};
      } else {
        std::cout << LegName(leg) << ": (" << FormatFixed(f.x(), 4) << ", " << FormatFixed(f.y(), 4)
                  << ") m, cell (" << cell.i << ", " << cell.j << ")\n";
      }
    }
    if (o->json) std::cout << j.dump(2) << std::endl;
    return 0;
  };
}

// ----------------------------------------------------------------------------------------- urdf
struct UrdfOptions {
  std::string output, robot;
};

std::function<int()> SetupUrdf(CLI::App& app) {
  auto o = std::make_shared<UrdfOptions>();
  app.add_option("-o,--output", o->output,
                 "URDF to write (.urdf); its stance file NAME.stance.yaml is written beside it")
      ->required();
  app.add_option("--robot", o->robot,
                 "a robot of the paper's kinematics: paper or a model file (.json, .yaml); "
                 "default paper")
      ->check(NonEmptyValue());
  return [o]() {
    if (LowerExtension(o->output) != ".urdf") {
      throw UsageError("-o: expected a file name ending in .urdf, got '" + o->output + "'");
    }
    const RobotModel model = RobotFromOption(o->robot);
    if (model.kinematics->Urdf() != nullptr) {
      throw UsageError("--robot: '" + o->robot + "' is a URDF robot already");
    }
    const std::string stance = StanceFileFor(o->output);
    if (!o->robot.empty()) {
      RequireDistinctPaths(o->output, "-o", o->robot, "--robot");
      RequireDistinctPaths(stance, "-o", o->robot, "--robot");
    }
    const std::string urdf_text = PaperUrdf(model);
    const std::string stance_text =
        PaperStance(model, std::filesystem::path(o->output).filename().string());
    WriteFileAtomically(
        o->output, [&](std::ostream& os) { os << urdf_text; }, false);
    WriteFileAtomically(
        stance, [&](std::ostream& os) { os << stance_text; }, false);
    std::cout << "wrote " << o->output << " and " << stance << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("fk", "leg forward kinematics: joints [deg] -> foot in the hip and body frames",
                 10, SetupFk);
FOOTHOLD_COMMAND("ik", "leg inverse kinematics: foot in the hip or body frame -> joints [deg]", 11,
                 SetupIk);
FOOTHOLD_COMMAND("urdf", "the paper's robot (or a model file of its kinematics) as URDF + stance",
                 13, SetupUrdf);
FOOTHOLD_COMMAND("footholds", "default footholds of Eq. 4 in metres and grid cells", 12,
                 SetupFootholds);

}  // namespace foothold::cli
