// robot: RobotModel (Tables 1-3), forward kinematics (Eq. 1), inverse kinematics, joint limits
// (Table 2) and the default footholds (Eq. 4-5). Frames as in docs/ROBOT.md.
#include <string>

#include "foothold/base/enum_names.h"
#include "foothold/base/error.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/robot_summary.h"
#include "py_convert.h"

namespace foothold::python {

namespace {

constexpr EnumNameTable<IkFailure, 5> kIkFailureNames{{{IkFailure::kNone, "none"},
                                                       {IkFailure::kOutOfReach, "out_of_reach"},
                                                       {IkFailure::kTooClose, "too_close"},
                                                       {IkFailure::kSingular, "singular"},
                                                       {IkFailure::kJointLimits, "joint_limits"}}};

std::string IkFailureName(IkFailure kind) {
  return std::string(EnumName(kIkFailureNames, kind).value_or("unknown"));
}

py::tuple RangeTuple(const JointRange& r) {
  return py::make_tuple(r.min_deg, r.max_deg);
}

JointRange RangeArg(const py::handle& obj, const char* name) {
  const Eigen::Vector2d v = Vector2Arg(obj, name);
  return JointRange{v.x(), v.y()};
}

// Applies `f(joints)` to every row of a (3,) or (N, 3) array of joint angles [deg] and returns
// (3,) or (N, 3).
template <typename F>
py::array_t<double> MapJointRows(const py::object& joints_deg, F f) {
  bool single = false;
  const DoubleArray q = RequireRows(joints_deg, "joints_deg", 3, &single);
  RequireFinite(q, "joints_deg");
  const py::ssize_t n = q.shape(0);
  py::array_t<double> out({n, py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < n; ++r) {
    const Eigen::Vector3d p = f(JointsFromDeg(q.data(r, 0)));
    for (int k = 0; k < 3; ++k) o(r, k) = p(k);
  }
  if (single) return out.reshape({py::ssize_t{3}});
  return out;
}

JointAngles SingleJointsArg(const py::object& joints_deg, const char* name) {
  const Eigen::Vector3d deg = Vector3Arg(joints_deg, name);
  return JointAngles::FromDegrees(deg.x(), deg.y(), deg.z());
}

}  // namespace

void BindRobot(py::module_& m) {
  py::class_<RobotModel>(m, "RobotModel",
                         "The quadruped's constant kinematic model (Tables 1-2, Eq. 2-3). Lengths "
                         "in metres, joint ranges in degrees. RobotModel() is the paper's robot.")
      .def(py::init<>(), "The paper's robot (Tables 1-2).")
      .def_static("paper", &RobotModel::Paper, "The paper's robot (Tables 1-2).")
      .def_static(
          "load",
          [](const std::string& path, bool propose_stance) {
            return LoadRobotModel(
                path, propose_stance ? MissingStance::kPropose : MissingStance::kRefuse);
          },
          py::arg("path"), py::arg("propose_stance") = false,
          "Loads a robot: a shipped name ('paper', 'go1', 'anymal_c'), a URDF (.urdf with "
          "its .stance.yaml beside it), a stance file (.stance.yaml), or a model file of "
          "the paper's kinematics (.json, .yaml, .yml; keys are the field names, missing "
          "keys keep the paper's values). A URDF without a stance file is refused, or with "
          "propose_stance=True given the proposed stance (docs/ROBOT.md, 'A stance from the URDF "
          "alone'). Raises InputError naming the file and the key or element.")
      .def(
          "summary",
          [](const RobotModel& r) {
            return py::module_::import("json").attr("loads")(RobotSummaryJson(r).dump());
          },
          "What was read of the robot, as `foothold robot --json` prints it (docs/JSON.md): legs, "
          "joints with axes and limits, collision shapes, masses, stance, skipped links, "
          "warnings.")
      .def_property_readonly(
          "is_urdf", [](const RobotModel& r) { return r.kinematics->Urdf() != nullptr; },
          "True for a robot read from a URDF (docs/ROBOT.md, 'URDF robots').")
      .def_property_readonly(
          "kinematics_source", [](const RobotModel& r) { return r.kinematics->Source(); },
          "Where the legs come from: \"the paper's kinematics (Eq. 1)\" or \"the URDF '<path>'\".")
      .def(
          "joint_names",
          [](const RobotModel& r, const py::object& leg) {
            const auto n = JointNames(r, LegArg(leg));
            return py::make_tuple(n[0], n[1], n[2]);
          },
          py::arg("leg"), "The names of the leg's three joints, from the trunk.")
      .def(
          "leg_joint_limits_deg",
          [](const RobotModel& r, const py::object& leg) {
            const auto ranges = JointRanges(r, LegArg(leg));
            py::array_t<double> a({py::ssize_t{3}, py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            for (int k = 0; k < 3; ++k) {
              o(k, 0) = ranges[k].min_deg;
              o(k, 1) = ranges[k].max_deg;
            }
            return a;
          },
          py::arg("leg"), "The leg's joint limits as a (3, 2) array [deg]: rows from the trunk.")
      .def(
          "leg_capsules",
          [](const RobotModel& r, const py::object& leg, const py::object& joints_deg) {
            py::list out;
            for (const LegCapsule& c :
                 LegCapsulesInBody(r, LegArg(leg), SingleJointsArg(joints_deg, "joints_deg"))) {
              py::dict d;
              d["a"] = ToArray(c.a_B);
              d["b"] = ToArray(c.b_B);
              d["radius"] = c.radius_m;
              d["link"] = c.link;
              d["body"] = c.body;
              out.append(d);
            }
            return out;
          },
          py::arg("leg"), py::arg("joints_deg"),
          "The leg model's collision capsules at the joints [deg], in the body frame: a list of "
          "dicts {a, b (3,) [m], radius [m], link, body (1 hip, 2 thigh, 3 shank)}.")
      .def_readwrite("rod_radius", &RobotModel::rod_radius, "Capsule radius of the rod c [m].")
      .def_readwrite("thigh_radius", &RobotModel::thigh_radius, "Capsule radius of the thigh [m].")
      .def_readwrite("shank_radius", &RobotModel::shank_radius, "Capsule radius of the shank [m].")
      .def(
          "save", [](const RobotModel& r, const std::string& path) { SaveRobotModelJson(r, path); },
          py::arg("path"), "Writes the model as JSON to `path` atomically (no partial file).")
      .def("to_json", &RobotModelToJsonString, "The model as JSON text (every key load accepts).")
      .def("validate", &RobotModel::Validate,
           "Checks the model (positive lengths, ranges, Eq. 2-3); raises InputError naming the "
           "first broken condition.")
      .def("validation_warnings", &RobotModel::ValidationWarnings,
           "Suspicious but usable conditions (the Eq. 2 upper bound), as a list of sentences.")
      .def_property_readonly("max_reach", &RobotModel::MaxReach,
                             "c + d + e, the largest side-sway-axis-to-foot distance [m].")
      .def_readwrite("a", &RobotModel::a, "Half body length [m] (Table 1).")
      .def_readwrite("b", &RobotModel::b, "Half body width [m] (Table 1).")
      .def_readwrite("c", &RobotModel::c, "Connecting rod, side-sway axis to hip joint [m].")
      .def_readwrite("d", &RobotModel::d, "Thigh length [m] (Table 1).")
      .def_readwrite("e", &RobotModel::e, "Shank length [m] (Table 1).")
      .def_readwrite("d_l", &RobotModel::d_l, "Distance between the left default footholds [m].")
      .def_readwrite("d_r", &RobotModel::d_r, "Distance between the right default footholds [m].")
      .def_readwrite("delta_b", &RobotModel::delta_b,
                     "Lateral offset of the default footholds outside the body [m] (Eq. 3-4).")
      .def_readwrite("body_height", &RobotModel::body_height_m,
                     "Height of the body centre above flat ground [m] (Section 6.2).")
      .def_readwrite("foot_radius", &RobotModel::foot_radius_m, "Foot contact sphere radius [m].")
      .def_property(
          "alpha_range_deg", [](const RobotModel& r) { return RangeTuple(r.alpha_deg); },
          [](RobotModel& r, const py::object& v) { r.alpha_deg = RangeArg(v, "alpha_range_deg"); },
          "Side-sway joint range (min, max) [deg] (Table 2).")
      .def_property(
          "beta_range_deg", [](const RobotModel& r) { return RangeTuple(r.beta_deg); },
          [](RobotModel& r, const py::object& v) { r.beta_deg = RangeArg(v, "beta_range_deg"); },
          "Hip joint range (min, max) [deg] (Table 2).")
      .def_property(
          "gamma_range_deg", [](const RobotModel& r) { return RangeTuple(r.gamma_deg); },
          [](RobotModel& r, const py::object& v) { r.gamma_deg = RangeArg(v, "gamma_range_deg"); },
          "Knee joint range (min, max) [deg] (Table 2).")
      .def_property_readonly(
          "joint_limits_deg",
          [](const RobotModel& r) {
            py::array_t<double> a({py::ssize_t{3}, py::ssize_t{2}});
            auto o = a.mutable_unchecked<2>();
            const JointRange* ranges[3] = {&r.alpha_deg, &r.beta_deg, &r.gamma_deg};
            for (int k = 0; k < 3; ++k) {
              o(k, 0) = ranges[k]->min_deg;
              o(k, 1) = ranges[k]->max_deg;
            }
            return a;
          },
          "Table 2 as a (3, 2) array: rows alpha, beta, gamma; columns min, max [deg].")
      .def("__repr__", [](const RobotModel& r) {
        return "RobotModel(a=" + std::to_string(r.a) + ", b=" + std::to_string(r.b) +
               ", c=" + std::to_string(r.c) + ", d=" + std::to_string(r.d) +
               ", e=" + std::to_string(r.e) + ", ...)";
      });

  py::class_<IkResult>(m, "IkResult",
                       "Answer of an inverse kinematics query. joints_deg is None when there is "
                       "no solution within Table 2's limits; `failure` then says why.")
      .def_property_readonly("ok", &IkResult::ok, "True when a solution within the limits exists.")
      .def_property_readonly(
          "joints_deg",
          [](const IkResult& r) -> py::object {
            if (!r.joints) return py::none();
            return JointsToDegArray(*r.joints);
          },
          "Chosen (alpha, beta, gamma) [deg], shape (3,), or None.")
      .def_property_readonly(
          "all_solutions_deg",
          [](const IkResult& r) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(r.all_solutions.size()), py::ssize_t{3}});
            auto o = a.mutable_unchecked<2>();
            for (std::size_t s = 0; s < r.all_solutions.size(); ++s) {
              const JointAngles& q = r.all_solutions[s];
              o(s, 0) = RadToDeg(q.alpha_rad);
              o(s, 1) = RadToDeg(q.beta_rad);
              o(s, 2) = RadToDeg(q.gamma_rad);
            }
            return a;
          },
          "Every exact solution of Eq. 1 (up to 4), shape (K, 3) [deg], inside or outside the "
          "limits.")
      .def_property_readonly(
          "failure_kind", [](const IkResult& r) { return IkFailureName(r.failure_kind); },
          "'none', 'out_of_reach', 'too_close', 'singular' or 'joint_limits'.")
      .def_readonly("failure", &IkResult::failure,
                    "Empty when solved; otherwise one sentence with the reason (as `foothold "
                    "ik` prints it).")
      .def("__repr__", [](const IkResult& r) {
        return r.ok() ? std::string("IkResult(ok)") : "IkResult(no solution: " + r.failure + ")";
      });

  m.def(
      "foot_in_hip",
      [](const py::object& joints_deg, const py::object& model) {
        const RobotModel r = ModelArg(model);
        return MapJointRows(joints_deg, [&](const JointAngles& q) { return FootInHipEq1(r, q); });
      },
      py::arg("joints_deg"), py::arg("model") = py::none(),
      "Forward kinematics, Eq. 1: the foot in the leg's hip frame H [m] for joint angles "
      "(alpha, beta, gamma) [deg], shape (3,) or (N, 3) -> (3,) or (N, 3). The same for every "
      "leg (H is mirrored per leg); the limits are not checked. `model`: RobotModel or None "
      "(the paper's robot).");
  m.def(
      "foot_in_body",
      [](const py::object& leg, const py::object& joints_deg, const py::object& model) {
        const RobotModel r = ModelArg(model);
        const Leg l = LegArg(leg);
        return MapJointRows(joints_deg, [&](const JointAngles& q) { return FootInBody(r, l, q); });
      },
      py::arg("leg"), py::arg("joints_deg"), py::arg("model") = py::none(),
      "Forward kinematics of `leg` ('LF', 'RF', 'LB', 'RB') in the body frame B (x along D, y "
      "left, z up, origin at the body centre) [m]; joints (alpha, beta, gamma) [deg], shape (3,) "
      "or (N, 3).");
  m.def(
      "hip_to_body",
      [](const py::object& leg, const py::object& p_hip, const py::object& model) {
        return ToArray(HipToBody(ModelArg(model), LegArg(leg), Vector3Arg(p_hip, "p_hip")));
      },
      py::arg("leg"), py::arg("p_hip"), py::arg("model") = py::none(),
      "A point of `leg`'s hip frame H [m], shape (3,), expressed in the body frame B [m].");
  m.def(
      "body_to_hip",
      [](const py::object& leg, const py::object& p_body, const py::object& model) {
        return ToArray(BodyToHip(ModelArg(model), LegArg(leg), Vector3Arg(p_body, "p_body")));
      },
      py::arg("leg"), py::arg("p_body"), py::arg("model") = py::none(),
      "A body-frame point [m], shape (3,), expressed in `leg`'s hip frame H [m].");
  m.def(
      "inverse_kinematics",
      [](const py::object& leg, const py::object& foot, const std::string& frame,
         const py::object& model, const py::object& reference_deg) {
        const RobotModel r = ModelArg(model);
        const Leg l = LegArg(leg);
        const Eigen::Vector3d p = Vector3Arg(foot, "foot");
        std::optional<JointAngles> reference;
        if (!reference_deg.is_none()) reference = SingleJointsArg(reference_deg, "reference_deg");
        if (frame == "hip" && !r.kinematics->HasEq1HipFrames()) {
          throw InputError("frame: the hip frame is Eq. 1's; a URDF robot takes frame='body'");
        }
        if (frame == "hip") return SolveLegIkHip(r, p, reference);
        if (frame == "body") return LegIkBody(r, l, p, reference);
        throw InputError("frame: expected 'hip' or 'body', got '" + frame + "'");
      },
      py::arg("leg"), py::arg("foot"), py::kw_only(), py::arg("frame") = "hip",
      py::arg("model") = py::none(), py::arg("reference_deg") = py::none(),
      "Inverse kinematics of `leg` for the foot position `foot` (3,) [m] in the hip frame of "
      "Eq. 1 (frame='hip', as `foothold ik --foot`) or the body frame (frame='body'). Returns "
      "an IkResult: joints_deg (alpha, beta, gamma) [deg] within Table 2, or None with the "
      "reason in `failure` (an unreachable foot is an answer, not an error). `reference_deg` "
      "(3,) [deg] picks the solution nearest to it.");
  m.def(
      "within_limits",
      [](const py::object& joints_deg, const py::object& model, const py::object& leg) {
        const RobotModel& r = ModelArg(model);
        const JointAngles q = SingleJointsArg(joints_deg, "joints_deg");
        if (leg.is_none() && !r.kinematics->HasEq1HipFrames())
          throw InputError("leg: a URDF robot's limits need the leg");
        return leg.is_none() ? WithinLimits(r, q) : WithinLimits(r, LegArg(leg), q);
      },
      py::arg("joints_deg"), py::arg("model") = py::none(), py::arg("leg") = py::none(),
      "True when the three joint angles [deg] lie inside the limits: Table 2's (all legs), or "
      "the URDF's joints of `leg`.");
  m.def(
      "limit_violations",
      [](const py::object& joints_deg, const py::object& model, const py::object& leg) {
        const RobotModel& r = ModelArg(model);
        const JointAngles q = SingleJointsArg(joints_deg, "joints_deg");
        if (leg.is_none() && !r.kinematics->HasEq1HipFrames())
          throw InputError("leg: a URDF robot's limits need the leg");
        return leg.is_none() ? DescribeLimitViolations(r, q)
                             : DescribeLimitViolations(r, LegArg(leg), q);
      },
      py::arg("joints_deg"), py::arg("model") = py::none(), py::arg("leg") = py::none(),
      "Empty string within the limits; otherwise one phrase naming every violated limit.");
  m.def(
      "default_footholds",
      [](const py::object& center, std::optional<double> heading_deg,
         std::optional<double> heading_rad, const py::object& model) {
        const auto feet =
            DefaultFootholds(ModelArg(model), PoseArgs(center, heading_deg, heading_rad));
        py::array_t<double> a({py::ssize_t{4}, py::ssize_t{2}});
        auto o = a.mutable_unchecked<2>();
        for (int k = 0; k < 4; ++k) {
          o(k, 0) = feet[static_cast<std::size_t>(k)].x();
          o(k, 1) = feet[static_cast<std::size_t>(k)].y();
        }
        return a;
      },
      py::arg("center"), py::kw_only(), py::arg("heading_deg") = py::none(),
      py::arg("heading_rad") = py::none(), py::arg("model") = py::none(),
      "Default footholds of Eq. 4-5, shape (4, 2) [m], rows in LEGS order (LF, RF, LB, RB), for "
      "the body centre `center` (x, y) [m] and exactly one of heading_deg [deg] / heading_rad "
      "[rad]. Centre (1.50, 1.43), heading 0: Table 6.");
  m.def(
      "default_foothold",
      [](const py::object& leg, const py::object& center, std::optional<double> heading_deg,
         std::optional<double> heading_rad, const py::object& model) {
        return ToArray(DefaultFoothold(ModelArg(model), PoseArgs(center, heading_deg, heading_rad),
                                       LegArg(leg)));
      },
      py::arg("leg"), py::arg("center"), py::kw_only(), py::arg("heading_deg") = py::none(),
      py::arg("heading_rad") = py::none(), py::arg("model") = py::none(),
      "Default foothold of `leg` (Eq. 4-5), shape (2,) [m].");
}

}  // namespace foothold::python
