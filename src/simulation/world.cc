#include "foothold/simulation/world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>

#include "foothold/base/error.h"
#include "mjcf_util.h"
#include "world_mujoco.h"

namespace foothold {

namespace {

using internal::Num;

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
// library instead keeps the text for World::last_warning(). Installed once, only if the
// application has not installed its own.
thread_local std::string g_last_mujoco_warning;
void RecordMujocoWarning(const char* message) {
  g_last_mujoco_warning = message;
}

// MuJoCo's default error handler prints and ends the process. The library's handler throws
// MujocoError instead; MuJoCo is built with unwind tables, so the exception passes through its
// frames to the World call that started it.
[[noreturn]] void ThrowMujocoError(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

std::mutex& LoadMutex() {
  // mj_loadXML keeps global parser state (the "last XML" of mj_saveLastXML).
  static std::mutex mutex;
  return mutex;
}

constexpr int kJointsPerLeg = 3;

// MuJoCo 2.2.2 preallocates dense constraint matrices of njmax^2 doubles, so these are kept to
// what the robot needs: a standing robot has about 4 feet x 4 contacts x 4 pyramid rows plus 24
// joint-limit rows. Step() reports an overflow (MuJoCo would drop contacts silently).
constexpr int kMaxContacts = 200;
constexpr int kMaxConstraintRows = 800;

double& Angle(JointAngles& q, int joint) {
  return joint == 0 ? q.alpha_rad : (joint == 1 ? q.beta_rad : q.gamma_rad);
}
double Angle(const JointAngles& q, int joint) {
  return joint == 0 ? q.alpha_rad : (joint == 1 ? q.beta_rad : q.gamma_rad);
}

}  // namespace

std::string_view RobotPartName(RobotPart part) {
  return EnumName(kRobotPartNames, part).value_or("unknown");
}

Eigen::Isometry3d LevelBasePose(const BodyPose2& pose, double body_z_W) {
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();
  X_W_B.linear() = Eigen::AngleAxisd(pose.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_W_B.translation() = Eigen::Vector3d(pose.p_W_center.x(), pose.p_W_center.y(), body_z_W);
  return X_W_B;
}

std::string MakeSceneMjcf(const RobotMjcf& robot, const TerrainMjcf& terrain,
                          const WorldOptions& options) {
  std::ostringstream xml;
  xml << "<mujoco model=\"foothold\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n"
      << "  <option timestep=\"" << Num(options.timestep_s)
      << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\" cone=\"pyramidal\"/>\n"
      << "  <size njmax=\"" << kMaxConstraintRows << "\" nconmax=\"" << kMaxContacts << '"';
  if (options.stack_mjtnums > 0) xml << " nstack=\"" << options.stack_mjtnums << '"';
  xml << "/>\n";
  if (!terrain.asset_xml.empty()) xml << "  <asset>\n" << terrain.asset_xml << "  </asset>\n";
  xml << "  <worldbody>\n"
      << terrain.worldbody_xml << robot.body_xml << "  </worldbody>\n"
      << "  <actuator>\n"
      << robot.actuator_xml << "  </actuator>\n"
      << "</mujoco>\n";
  return xml.str();
}

struct World::Impl {
  mjModel* m{nullptr};
  mjData* d{nullptr};
  mjData* scratch{nullptr};  // CenterOfMassAt's configuration, apart from the simulated state
  int base_qpos{0};
  int base_dof{0};
  int trunk_body{0};
  std::array<std::array<int, kJointsPerLeg>, 4> qpos_adr{};
  std::array<std::array<int, kJointsPerLeg>, 4> dof_adr{};
  std::array<std::array<int, kJointsPerLeg>, 4> actuator{};
  std::array<int, 4> foot_site{};
  bool foot_point_below_sphere{false};  // RobotMjcf::foot_point_below_sphere
  std::array<int, 4> foot_geom{};
  /// Per geom: robot part index (or -1 for a terrain geom) and leg index (or -1).
  std::vector<int> geom_part;
  std::vector<int> geom_leg;
  std::vector<char> geom_is_terrain;
  std::vector<int> terrain_box_geoms;
  mjtByte terrain_group[mjNGROUP]{};
  double robot_mass{0.0};

  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (scratch != nullptr) mj_deleteData(scratch);
    if (m != nullptr) mj_deleteModel(m);
  }

  int Id(int type, const std::string& name) const {
    const int id = mj_name2id(m, type, name.c_str());
    FOOTHOLD_CHECK(id >= 0, "MuJoCo object '" << name << "' is missing from the generated model");
    return id;
  }
};

World::World(const RobotModel& robot, const Terrain& terrain, const WorldOptions& options)
    : robot_(robot), options_(options), impl_(std::make_unique<Impl>()) {
  if (!(std::isfinite(options.timestep_s) && options.timestep_s > 0.0 &&
        options.timestep_s <= 0.01)) {
    throw InputError("world options: timestep_s = " + std::to_string(options.timestep_s) +
                     " s must be in (0, 0.01]");
  }
  if (options.stack_mjtnums < 0 || options.stack_mjtnums > kMaxStackMjtNums) {
    throw InputError("world options: stack_mjtnums = " + std::to_string(options.stack_mjtnums) +
                     " must be in [0, " + std::to_string(kMaxStackMjtNums) + "]");
  }
  const RobotMjcf robot_mjcf = MakeRobotMjcf(robot_, options_.robot);
  stance_joints_ = robot_mjcf.reference_joints;
  impl_->foot_point_below_sphere = robot_mjcf.foot_point_below_sphere;
  terrain_mjcf_ = MakeTerrainMjcf(terrain, options_.terrain);
  mjcf_ = MakeSceneMjcf(robot_mjcf, terrain_mjcf_, options_);

  {
    std::lock_guard<std::mutex> lock(LoadMutex());
    if (mju_user_warning == nullptr) mju_user_warning = RecordMujocoWarning;
    if (mju_user_error == nullptr) mju_user_error = ThrowMujocoError;
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* kFile = "foothold_scene.xml";
    FOOTHOLD_CHECK(mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(mjcf_.size())) == 0,
                   "cannot create the MuJoCo virtual file");
    const int index = mj_findFileVFS(vfs.get(), kFile);
    FOOTHOLD_CHECK(index >= 0, "MuJoCo virtual file not found");
    std::memcpy(vfs->filedata[index], mjcf_.data(), mjcf_.size());
    char error[1024] = "";
    impl_->m = mj_loadXML(kFile, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    // The compiler runs the engine once; an engine error there (e.g. a stack too small for
    // WorldOptions::stack_mjtnums) is MuJoCo's, any other rejection is a bug in the MJCF.
    if (impl_->m == nullptr && std::strstr(error, "engine error") != nullptr) {
      throw MujocoError(std::string("MuJoCo error while compiling the model: ") + error);
    }
    FOOTHOLD_CHECK(impl_->m != nullptr, "MuJoCo rejected the generated MJCF: " << error);
  }
  mjModel* m = impl_->m;
  if (terrain_mjcf_.kind == "hfield") {
    FOOTHOLD_CHECK(m->nhfield == 1 && m->hfield_nrow[0] == terrain_mjcf_.hfield_nrow &&
                       m->hfield_ncol[0] == terrain_mjcf_.hfield_ncol,
                   "height field size mismatch");
    std::copy(terrain_mjcf_.hfield_data.begin(), terrain_mjcf_.hfield_data.end(),
              m->hfield_data + m->hfield_adr[0]);
  }
  impl_->d = mj_makeData(m);
  FOOTHOLD_CHECK(impl_->d != nullptr, "mj_makeData failed");

  const int base_joint = impl_->Id(mjOBJ_JOINT, "base");
  impl_->base_qpos = m->jnt_qposadr[base_joint];
  impl_->base_dof = m->jnt_dofadr[base_joint];
  impl_->trunk_body = impl_->Id(mjOBJ_BODY, "trunk");
  impl_->geom_part.assign(m->ngeom, -1);
  impl_->geom_leg.assign(m->ngeom, -1);
  impl_->geom_is_terrain.assign(m->ngeom, 0);
  // Robot geoms are classified by the body they move with (robot_mjcf.h): the trunk, and per leg
  // the hip (the rod), the thigh and the shank, whose foot sphere is the foot.
  const auto classify_body = [&](int body, RobotPart part, int leg) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != body || m->geom_group[g] != kRobotGeomGroup) continue;
      impl_->geom_part[g] = static_cast<int>(part);
      impl_->geom_leg[g] = leg;
    }
  };
  classify_body(impl_->trunk_body, RobotPart::kTrunk, -1);
  for (const Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int joint = impl_->Id(mjOBJ_JOINT, JointName(leg, j));
      impl_->qpos_adr[l][j] = m->jnt_qposadr[joint];
      impl_->dof_adr[l][j] = m->jnt_dofadr[joint];
      impl_->actuator[l][j] = impl_->Id(mjOBJ_ACTUATOR, JointName(leg, j));
    }
    const std::string name(LegName(leg));
    impl_->foot_site[l] = impl_->Id(mjOBJ_SITE, name + "_foot");
    impl_->foot_geom[l] = impl_->Id(mjOBJ_GEOM, name + "_foot");
    const std::array<std::pair<const char*, RobotPart>, 3> parts{
        {{"_hip", RobotPart::kRod}, {"_thigh", RobotPart::kThigh}, {"_shank", RobotPart::kShank}}};
    for (const auto& [suffix, part] : parts) {
      classify_body(impl_->Id(mjOBJ_BODY, name + suffix), part, l);
    }
    impl_->geom_part[impl_->foot_geom[l]] = static_cast<int>(RobotPart::kFoot);
  }
  for (int g = 0; g < m->ngeom; ++g) {
    impl_->geom_is_terrain[g] = (m->geom_bodyid[g] == 0 && m->geom_group[g] == kTerrainGeomGroup);
    if (GeomName(g).rfind(internal::kTerrainBoxGeomPrefix, 0) == 0) {
      impl_->terrain_box_geoms.push_back(g);
    }
  }
  impl_->terrain_group[kTerrainGeomGroup] = 1;
  for (int b = 1; b < m->nbody; ++b) impl_->robot_mass += m->body_mass[b];
  Reset();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::Reset() {
  mj_resetData(impl_->m, impl_->d);
  for (const Leg leg : kAllLegs) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      impl_->d->ctrl[impl_->actuator[LegIndex(leg)][j]] = Angle(stance_joints_[LegIndex(leg)], j);
    }
  }
  last_warning_.clear();
  mj_forward(impl_->m, impl_->d);
}

void World::SetBasePose(const Eigen::Isometry3d& X_W_B) {
  FOOTHOLD_CHECK(X_W_B.matrix().allFinite(), "non-finite base pose");
  mjtNum* qpos = impl_->d->qpos + impl_->base_qpos;
  const Eigen::Quaterniond quat(X_W_B.rotation());
  qpos[0] = X_W_B.translation().x();
  qpos[1] = X_W_B.translation().y();
  qpos[2] = X_W_B.translation().z();
  qpos[3] = quat.w();
  qpos[4] = quat.x();
  qpos[5] = quat.y();
  qpos[6] = quat.z();
  for (int k = 0; k < 6; ++k) impl_->d->qvel[impl_->base_dof + k] = 0.0;
  mj_forward(impl_->m, impl_->d);
}

void World::CheckTargets(const LegJointArray& q, const char* what) const {
  for (const Leg leg : kAllLegs) {
    const JointAngles& ql = q[LegIndex(leg)];
    if (!std::isfinite(ql.alpha_rad) || !std::isfinite(ql.beta_rad) ||
        !std::isfinite(ql.gamma_rad) || !WithinLimits(robot_, leg, ql)) {
      const std::string detail =
          std::isfinite(ql.alpha_rad) && std::isfinite(ql.beta_rad) && std::isfinite(ql.gamma_rad)
              ? DescribeLimitViolations(robot_, leg, ql)
              : std::string("a joint angle is not finite");
      throw InputError(std::string(what) + " for leg " + std::string(LegName(leg)) + ": " + detail);
    }
  }
}

void World::SetJointPositions(const LegJointArray& q) {
  CheckTargets(q, "joint positions");
  for (const Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    for (int j = 0; j < kJointsPerLeg; ++j) {
      impl_->d->qpos[impl_->qpos_adr[l][j]] = Angle(q[l], j);
      impl_->d->qvel[impl_->dof_adr[l][j]] = 0.0;
      impl_->d->ctrl[impl_->actuator[l][j]] = Angle(q[l], j);
    }
  }
  mj_forward(impl_->m, impl_->d);
}

void World::SetJointTargets(const LegJointArray& q_target) {
  CheckTargets(q_target, "joint targets");
  for (const Leg leg : kAllLegs) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      impl_->d->ctrl[impl_->actuator[LegIndex(leg)][j]] = Angle(q_target[LegIndex(leg)], j);
    }
  }
}

void World::SetLegJointTargets(Leg leg, const JointAngles& q_target) {
  LegJointArray all = JointTargets();
  all[LegIndex(leg)] = q_target;
  SetJointTargets(all);
}

bool World::Step(int steps) {
  FOOTHOLD_CHECK(steps >= 0, "negative step count " << steps);
  mjData* d = impl_->d;
  constexpr int kWatchedCount = 5;
  const int kWatched[kWatchedCount] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC,
                                       mjWARN_CONTACTFULL, mjWARN_CNSTRFULL};
  const char* kWhat[kWatchedCount] = {
      "bad position in degree of freedom", "bad velocity in degree of freedom",
      "bad acceleration in degree of freedom",
      "contact buffer full, contacts needed:", "constraint buffer full, rows needed:"};
  int before[kWatchedCount];
  for (int k = 0; k < kWatchedCount; ++k) before[k] = d->warning[kWatched[k]].number;
  for (int s = 0; s < steps; ++s) {
    try {
      mj_step(impl_->m, d);
    } catch (const MujocoError& e) {
      std::ostringstream out;
      out << e.what() << " (at t = " << d->time << " s)";
      last_warning_ = out.str();
      return false;
    }
    for (int k = 0; k < kWatchedCount; ++k) {
      if (d->warning[kWatched[k]].number != before[k]) {
        std::ostringstream out;
        out << "MuJoCo failure at t = " << d->time << " s: " << kWhat[k] << ' '
            << d->warning[kWatched[k]].lastinfo;
        if (!g_last_mujoco_warning.empty()) out << " (" << g_last_mujoco_warning << ")";
        last_warning_ = out.str();
        return false;
      }
    }
  }
  return true;
}

double World::time_s() const {
  return impl_->d->time;
}

Eigen::Isometry3d World::BasePose() const {
  const int b = impl_->trunk_body;
  const mjtNum* q = impl_->d->xquat + 4 * b;
  const mjtNum* p = impl_->d->xpos + 3 * b;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

Eigen::Vector3d World::BaseLinearVelocity() const {
  const mjtNum* v = impl_->d->qvel + impl_->base_dof;  // free joint: linear velocity in W first
  return {v[0], v[1], v[2]};
}

LegJointArray World::JointPositions() const {
  LegJointArray q{};
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < kJointsPerLeg; ++j) Angle(q[l], j) = impl_->d->qpos[impl_->qpos_adr[l][j]];
  }
  return q;
}

LegJointArray World::JointTargets() const {
  LegJointArray q{};
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < kJointsPerLeg; ++j) Angle(q[l], j) = impl_->d->ctrl[impl_->actuator[l][j]];
  }
  return q;
}

std::array<Eigen::Vector3d, 4> World::JointTorques() const {
  std::array<Eigen::Vector3d, 4> tau{};
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < kJointsPerLeg; ++j) {
      tau[l][j] = impl_->d->actuator_force[impl_->actuator[l][j]];
    }
  }
  return tau;
}

Eigen::Vector3d World::FootPosition(Leg leg) const {
  if (impl_->foot_point_below_sphere) {
    // FootInBody of a URDF robot: foot_radius below the sphere's centre along body z.
    return FootSphereCenter(leg) - robot_.foot_radius_m * BasePose().linear().col(2);
  }
  const mjtNum* p = impl_->d->site_xpos + 3 * impl_->foot_site[LegIndex(leg)];
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d World::FootSphereCenter(Leg leg) const {
  const mjtNum* p = impl_->d->geom_xpos + 3 * impl_->foot_geom[LegIndex(leg)];
  return {p[0], p[1], p[2]};
}

double World::RobotMassKg() const {
  return impl_->robot_mass;
}

Eigen::Vector3d World::CenterOfMassAt(const Eigen::Isometry3d& X_W_B,
                                      const LegJointArray& q) const {
  FOOTHOLD_CHECK(X_W_B.matrix().allFinite(), "non-finite base pose");
  Impl& impl = *impl_;
  if (impl.scratch == nullptr) impl.scratch = mj_makeData(impl.m);
  FOOTHOLD_CHECK(impl.scratch != nullptr, "MuJoCo could not allocate its data");
  mjtNum* qpos = impl.scratch->qpos;
  const Eigen::Quaterniond quat(X_W_B.rotation());
  const std::array<double, 7> base{X_W_B.translation().x(),
                                   X_W_B.translation().y(),
                                   X_W_B.translation().z(),
                                   quat.w(),
                                   quat.x(),
                                   quat.y(),
                                   quat.z()};
  for (int k = 0; k < 7; ++k) qpos[impl.base_qpos + k] = base[static_cast<std::size_t>(k)];
  for (const Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    for (int j = 0; j < kJointsPerLeg; ++j) qpos[impl.qpos_adr[l][j]] = Angle(q[l], j);
  }
  mj_kinematics(impl.m, impl.scratch);
  mj_comPos(impl.m, impl.scratch);
  const mjtNum* p = impl.scratch->subtree_com + 3 * impl.trunk_body;
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d World::RobotCenterOfMass() const {
  // The trunk is the root of the robot's tree: its subtree is the whole robot.
  const mjtNum* p = impl_->d->subtree_com + 3 * impl_->trunk_body;
  return {p[0], p[1], p[2]};
}

void World::CollectContacts(std::vector<RobotContact>* out) const {
  FOOTHOLD_CHECK(out != nullptr, "null output");
  out->clear();
  const mjModel* m = impl_->m;
  const mjData* d = impl_->d;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    int robot_geom = -1, terrain_geom = -1;
    double sign = 1.0;  // MuJoCo's normal points from geom1 to geom2
    if (impl_->geom_part[c.geom2] >= 0 && impl_->geom_is_terrain[c.geom1]) {
      robot_geom = c.geom2;
      terrain_geom = c.geom1;
    } else if (impl_->geom_part[c.geom1] >= 0 && impl_->geom_is_terrain[c.geom2]) {
      robot_geom = c.geom1;
      terrain_geom = c.geom2;
      sign = -1.0;
    } else {
      continue;
    }
    RobotContact rc;
    rc.part = static_cast<RobotPart>(impl_->geom_part[robot_geom]);
    if (impl_->geom_leg[robot_geom] >= 0) rc.leg = kAllLegs[impl_->geom_leg[robot_geom]];
    rc.terrain_geom = terrain_geom;
    rc.p_W = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
    rc.normal_W = sign * Eigen::Vector3d(c.frame[0], c.frame[1], c.frame[2]);
    mjtNum force[6];
    mj_contactForce(m, d, i, force);
    rc.normal_force_N = force[0];
    rc.distance_m = c.dist;
    out->push_back(rc);
  }
}

std::vector<RobotContact> World::Contacts() const {
  std::vector<RobotContact> out;
  CollectContacts(&out);
  return out;
}

std::array<bool, 4> World::FeetInContact() const {
  std::array<bool, 4> in_contact{false, false, false, false};
  const mjData* d = impl_->d;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    for (int l = 0; l < 4; ++l) {
      if ((c.geom1 == impl_->foot_geom[l] && impl_->geom_is_terrain[c.geom2]) ||
          (c.geom2 == impl_->foot_geom[l] && impl_->geom_is_terrain[c.geom1])) {
        in_contact[l] = true;
      }
    }
  }
  return in_contact;
}

bool World::AnyNonFootContact() const {
  const mjData* d = impl_->d;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    for (const int g : {c.geom1, c.geom2}) {
      const int other = g == c.geom1 ? c.geom2 : c.geom1;
      if (impl_->geom_part[g] >= 0 && impl_->geom_part[g] != static_cast<int>(RobotPart::kFoot) &&
          impl_->geom_is_terrain[other]) {
        return true;
      }
    }
  }
  return false;
}

namespace {

// Outward unit normal of the face of terrain geom `g` at world point p (facing the ray `dir`).
Eigen::Vector3d TerrainNormal(const mjModel* m, const mjData* d, int g, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& dir) {
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
  const Eigen::Vector3d pos(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
  const Eigen::Vector3d p_L = R.transpose() * (p - pos);
  Eigen::Vector3d n_L(0.0, 0.0, 1.0);
  const mjtNum* size = m->geom_size + 3 * g;
  if (m->geom_type[g] == mjGEOM_BOX) {
    int face = 0;
    double best = -1.0;
    for (int i = 0; i < 3; ++i) {
      const double t = std::abs(p_L[i]) / size[i];
      if (t > best) {
        best = t;
        face = i;
      }
    }
    n_L = Eigen::Vector3d::Zero();
    n_L[face] = p_L[face] >= 0.0 ? 1.0 : -1.0;
  } else if (m->geom_type[g] == mjGEOM_HFIELD) {
    const int h = m->geom_dataid[g];
    const int nrow = m->hfield_nrow[h];
    const int ncol = m->hfield_ncol[h];
    const mjtNum* hs = m->hfield_size + 4 * h;
    const float* data = m->hfield_data + m->hfield_adr[h];
    const double dx = 2.0 * hs[0] / (ncol - 1);
    const double dy = 2.0 * hs[1] / (nrow - 1);
    const double gx = (p_L.x() + hs[0]) / dx;
    const double gy = (p_L.y() + hs[1]) / dy;
    const int c = std::clamp(static_cast<int>(std::floor(gx)), 0, ncol - 2);
    const int r = std::clamp(static_cast<int>(std::floor(gy)), 0, nrow - 2);
    auto z = [&](int rr, int cc) { return static_cast<double>(data[rr * ncol + cc]) * hs[2]; };
    // MuJoCo splits each grid square along the diagonal (c, r)-(c+1, r+1).
    const Eigen::Vector3d v00(0.0, 0.0, z(r, c));
    const Eigen::Vector3d v11(dx, dy, z(r + 1, c + 1));
    Eigen::Vector3d n;
    if (gx - c >= gy - r) {
      const Eigen::Vector3d v10(dx, 0.0, z(r, c + 1));
      n = (v10 - v00).cross(v11 - v00);
    } else {
      const Eigen::Vector3d v01(0.0, dy, z(r + 1, c));
      n = (v11 - v00).cross(v01 - v00);
    }
    n_L = n.normalized();
  }
  Eigen::Vector3d n_W = R * n_L;
  if (n_W.dot(dir) > 0.0) n_W = -n_W;
  return n_W;
}

}  // namespace

std::optional<TerrainRayHit> World::CastTerrainRay(const Eigen::Vector3d& p_W,
                                                   const Eigen::Vector3d& dir_W) const {
  const double norm = dir_W.norm();
  FOOTHOLD_CHECK(norm > 0.0 && std::isfinite(norm) && p_W.allFinite(), "bad ray");
  const Eigen::Vector3d u = dir_W / norm;
  const mjtNum pnt[3] = {p_W.x(), p_W.y(), p_W.z()};
  const mjtNum vec[3] = {u.x(), u.y(), u.z()};
  int geom = -1;
  const mjtNum x = mj_ray(impl_->m, impl_->d, pnt, vec, impl_->terrain_group, 1, -1, &geom);
  if (x < 0.0 || geom < 0) return std::nullopt;
  TerrainRayHit hit;
  hit.distance_m = x;
  hit.p_W = p_W + x * u;
  hit.geom = geom;
  hit.normal_W = TerrainNormal(impl_->m, impl_->d, geom, hit.p_W, u);
  return hit;
}

std::string World::GeomName(int geom) const {
  FOOTHOLD_CHECK(geom >= 0 && geom < impl_->m->ngeom, "geom id " << geom);
  const char* name = mj_id2name(impl_->m, mjOBJ_GEOM, geom);
  return name != nullptr ? name : std::string();
}

std::vector<int> World::TerrainBoxGeoms() const {
  return impl_->terrain_box_geoms;
}

namespace internal {

const mjModel* WorldMujoco::Model(const World& world) {
  return world.impl_->m;
}
mjData* WorldMujoco::Data(World& world) {
  return world.impl_->d;
}

}  // namespace internal

}  // namespace foothold
