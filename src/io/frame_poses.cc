#include "foothold/io/frame_poses.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/geometry.h"
#include "foothold/base/json_parse.h"

namespace foothold {
namespace {

using Json = nlohmann::ordered_json;

std::string Where(const std::string& what, std::size_t index, std::string_view key) {
  std::ostringstream out;
  out << what << ": frame " << index;
  if (!key.empty()) out << ", key \"" << key << "\"";
  return out.str();
}

// `count` finite numbers.
std::vector<double> ParseNumbers(const Json& value, std::size_t count, const std::string& where,
                                 const char* what) {
  if (!value.is_array() || value.size() != count) throw InputError(where + ": " + what);
  std::vector<double> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    if (!value[k].is_number() || !std::isfinite(value[k].get<double>())) {
      throw InputError(where + ": element " + std::to_string(k) + " is not a finite number");
    }
    out[k] = value[k].get<double>();
  }
  return out;
}

PoseArray ParsePose(const Json& value, const std::string& where) {
  const std::vector<double> v = ParseNumbers(
      value, 6, where, "a pose is an array of 6 numbers [x, y, z, roll_deg, pitch_deg, yaw_deg]");
  PoseArray out{};
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

double ParseFinite(const Json& value, const std::string& where, const char* what) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw InputError(where + ": " + what);
  }
  return value.get<double>();
}

DepthIntrinsics ParseIntrinsics(const Json& value, const std::string& where) {
  const std::vector<double> v = ParseNumbers(
      value, 4, where, "the intrinsics are an array of 4 numbers [fx, fy, cx, cy] in pixels");
  const DepthIntrinsics k{v[0], v[1], v[2], v[3]};
  if (const auto problem = DepthIntrinsicsProblem(k)) throw InputError(where + ": " + *problem);
  return k;
}

double ParseDepthScale(const Json& value, const std::string& where) {
  const double scale = ParseFinite(value, where, "must be a finite number of metres per unit");
  if (const auto problem = DepthScaleProblem(scale)) throw InputError(where + ": " + *problem);
  return scale;
}

PoseCovariance ParseCovariance(const Json& value, const std::string& where) {
  const std::vector<double> v = ParseNumbers(value, 36, where,
                                             "a covariance is an array of 36 numbers, the 6 x 6 "
                                             "matrix row by row");
  PoseCovariance c;
  for (int k = 0; k < 36; ++k) c(k / 6, k % 6) = v[k];
  RequireCovariance(c, where);
  return c;
}

std::string ParseString(const Json& value, const std::string& where) {
  if (!value.is_string()) throw InputError(where + ": must be a string");
  return value.get<std::string>();
}

// A file name inside the folder: relative, not empty, no "..", no NUL.
void RequireInsideFolder(const std::string& file, const std::string& where) {
  const std::filesystem::path p(file);
  bool up = false;
  for (const auto& part : p) up = up || part == "..";
  if (file.find('\0') != std::string::npos) {
    throw InputError(where + ": '" + QuoteForMessage(file) +
                     "' holds a NUL character (shown as a space); a file name cannot");
  }
  if (file.empty() || p.is_absolute() || up) {
    throw InputError(where + ": '" + QuoteForMessage(file) +
                     "' must be a file name relative to the folder, without '..'");
  }
}

// The value of `key` into `out`; false for an unknown key.
bool ParseKey(const std::string& key, const Json& value, const std::string& where, FramePose& out,
              std::optional<DepthIntrinsics>& intrinsics, std::optional<double>& depth_scale) {
  if (key == "file") {
    out.file = ParseString(value, where);
    RequireInsideFolder(out.file, where);
  } else if (key == "camera") {
    out.camera = ParseString(value, where);
  } else if (key == "intrinsics") {
    intrinsics = ParseIntrinsics(value, where);
  } else if (key == "depth_scale") {
    depth_scale = ParseDepthScale(value, where);
  } else if (key == "time") {
    out.time = ParseFinite(value, where, "must be a finite number of seconds");
  } else if (key == "true") {
    out.truth = ParsePose(value, where);
  } else if (key == "initial") {
    out.initial = ParsePose(value, where);
  } else if (key == "covariance") {
    out.covariance = ParseCovariance(value, where);
  } else if (key == "estimated") {
    out.estimated = ParsePose(value, where);
  } else if (key == "estimated_covariance") {
    out.estimated_covariance = ParseCovariance(value, where);
  } else if (key == "status") {
    out.status = ParseString(value, where);
  } else {
    return false;
  }
  return true;
}

// "intrinsics" and "depth_scale" together make the frame a depth image; one alone is an error.
std::optional<DepthCamera> DepthOf(const std::optional<DepthIntrinsics>& intrinsics,
                                   const std::optional<double>& depth_scale,
                                   const std::string& what, std::size_t index) {
  if (intrinsics.has_value() != depth_scale.has_value()) {
    const char* missing = intrinsics ? "depth_scale" : "intrinsics";
    throw InputError(Where(what, index, missing) +
                     ": missing; a depth image's entry carries both \"intrinsics\" and "
                     "\"depth_scale\" (a cloud's neither)");
  }
  if (!intrinsics) return std::nullopt;
  return DepthCamera{*intrinsics, *depth_scale};
}

FramePose ParseEntry(const Json& entry, const std::string& what, std::size_t index) {
  if (!entry.is_object()) throw InputError(Where(what, index, "") + ": must be an object");
  FramePose out;
  std::optional<DepthIntrinsics> intrinsics;
  std::optional<double> depth_scale;
  for (const auto& [key, value] : entry.items()) {
    if (!ParseKey(key, value, Where(what, index, key), out, intrinsics, depth_scale)) {
      throw InputError(Where(what, index, key) +
                       ": unknown key (expected file, camera, intrinsics, depth_scale, time, "
                       "true, initial, covariance, estimated, estimated_covariance, status)");
    }
  }
  if (!entry.contains("file")) throw InputError(Where(what, index, "file") + ": missing");
  if (!entry.contains("initial")) throw InputError(Where(what, index, "initial") + ": missing");
  out.depth = DepthOf(intrinsics, depth_scale, what, index);
  return out;
}

// Every frame has a time or none has; each is later than the one before.
void RequireTimeAfter(const std::vector<FramePose>& list, std::size_t k, const std::string& what) {
  const FramePose& f = list[k];
  if (f.time.has_value() != list.front().time.has_value()) {
    throw InputError(Where(what, k, "time") +
                     (f.time ? ": given, but frame 0 has none" : ": missing, but frame 0 has one") +
                     "; every frame of a list carries a time, or none does");
  }
  if (k == 0 || !f.time || *f.time > *list[k - 1].time) return;
  std::ostringstream out;
  out.precision(17);
  out << Where(what, k, "time") << ": " << *f.time << " s is not after frame " << k - 1 << "'s "
      << *list[k - 1].time << " s; frames whose time goes backwards (or stands still) cannot be "
      << "ordered";
  throw InputError(out.str());
}

std::string IntrinsicsText(const std::optional<DepthCamera>& depth) {
  if (!depth) return "none (a cloud file)";
  return Json(depth->intrinsics.ToArray()).dump();
}

// Frame `k` against the frames before it: its file listed once, the same camera (name and
// intrinsics), a time when frame 0 has one and only then, later than frame k - 1's.
void RequireConsistent(const std::vector<FramePose>& list, std::size_t k, const std::string& what,
                       std::set<std::string>& files) {
  const FramePose& f = list[k];
  const FramePose& first = list.front();
  // "f.pcd", "./f.pcd" and ".//f.pcd" are one file (links are compared by FrameFolderFiles).
  if (!files.insert(std::filesystem::path(f.file).lexically_normal().string()).second) {
    throw InputError(Where(what, k, "file") + ": '" + QuoteForMessage(f.file) +
                     "' is listed twice");
  }
  if (f.camera != first.camera) {
    throw InputError(Where(what, k, "camera") + ": '" + QuoteForMessage(f.camera) +
                     "' differs from frame 0's '" + QuoteForMessage(first.camera) +
                     "' (a missing camera is ''); frames of different cameras cannot be mapped "
                     "together");
  }
  if ((f.depth.has_value() != first.depth.has_value()) ||
      (f.depth && f.depth->intrinsics != first.depth->intrinsics)) {
    throw InputError(Where(what, k, "intrinsics") + ": " + IntrinsicsText(f.depth) +
                     " differs from frame 0's " + IntrinsicsText(first.depth) +
                     "; frames of different cameras cannot be mapped together");
  }
  RequireTimeAfter(list, k, what);
}

Json PoseJson(const PoseArray& a) {
  return Json(std::vector<double>(a.begin(), a.end()));
}

Json CovarianceJson(const PoseCovariance& c) {
  std::vector<double> v(36);
  for (int k = 0; k < 36; ++k) v[k] = c(k / 6, k % 6);
  return Json(v);
}

}  // namespace

void RequireCovariance(const PoseCovariance& c, const std::string& what) {
  std::ostringstream out;
  out.precision(17);
  out << what << ": ";
  for (int k = 0; k < 36; ++k) {
    if (std::isfinite(c(k / 6, k % 6))) continue;
    out << "element (" << k / 6 << ", " << k % 6 << ") is not finite";
    throw InputError(out.str());
  }
  const double largest = c.cwiseAbs().maxCoeff();
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      if (std::abs(c(i, j) - c(j, i)) <= 1e-9 * largest) continue;
      out << "not symmetric: element (" << i << ", " << j << ") is " << c(i, j) << ", (" << j
          << ", " << i << ") " << c(j, i) << " (a covariance is symmetric to 1e-9 of its largest "
          << "element)";
      throw InputError(out.str());
    }
  }
  const double smallest =
      Eigen::SelfAdjointEigenSolver<PoseCovariance>(c, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (Eigen::LLT<PoseCovariance>(c).info() != Eigen::Success || !(smallest > 0.0)) {
    out << "not positive definite (smallest eigenvalue " << smallest
        << "); every direction of the pose needs a variance above 0";
    throw InputError(out.str());
  }
}

Eigen::Isometry3d PoseFromArray(const PoseArray& a) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(a[0], a[1], a[2]);
  X.linear() = (Eigen::AngleAxisd(a[5] / kDegPerRad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(a[4] / kDegPerRad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(a[3] / kDegPerRad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

PoseArray PoseToArray(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.rotation();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll = 0.0, yaw = 0.0;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: all of the rotation about z in yaw
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  const Eigen::Vector3d t = X.translation();
  return {t.x(), t.y(), t.z(), roll * kDegPerRad, pitch * kDegPerRad, yaw * kDegPerRad};
}

std::vector<FramePose> ParseFramePoses(std::string_view text, const std::string& what) {
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(what + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_array()) throw InputError(what + ": must be a JSON array of frames");
  if (doc.empty()) throw InputError(what + ": lists no frame");
  if (doc.size() > kMaxFramePoses) {
    throw InputError(what + ": lists " + std::to_string(doc.size()) + " frames, more than the " +
                     std::to_string(kMaxFramePoses) + " one list may hold");
  }
  std::vector<FramePose> out;
  std::set<std::string> files;
  for (std::size_t k = 0; k < doc.size(); ++k) {
    out.push_back(ParseEntry(doc[k], what, k));
    RequireConsistent(out, k, what, files);
  }
  return out;
}

std::vector<std::string> FrameFolderFiles(const std::string& dir,
                                          const std::vector<FramePose>& poses,
                                          const std::string& list) {
  namespace fs = std::filesystem;
  const std::string what =
      list.empty() ? "pose list '" + (fs::path(dir) / "poses.json").string() + "'" : list;
  std::error_code ec;
  const fs::path folder = fs::canonical(dir, ec);
  if (ec) throw InputError("frame folder '" + dir + "' cannot be opened: " + ec.message());
  std::vector<std::string> paths;
  std::set<fs::path> seen;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const fs::path path = fs::path(dir) / poses[k].file;
    const std::string where = Where(what, k, "file") + ": '" + QuoteForMessage(poses[k].file) + "'";
    const fs::path real = fs::canonical(path, ec);
    if (ec) {
      const bool loop = ec == std::errc::too_many_symbolic_link_levels;
      throw InputError(where + (loop ? " is a loop of symbolic links" : " does not exist") +
                       " in the folder '" + dir + "'");
    }
    // The file a link leads to must be inside the folder too: "no '..'" holds for links.
    const auto [end, _] = std::mismatch(folder.begin(), folder.end(), real.begin(), real.end());
    if (end != folder.end()) {
      throw InputError(where + " leads out of the folder '" + dir + "' (to '" + real.string() +
                       "'); a frame's file must be inside its folder");
    }
    if (!seen.insert(real).second) {
      throw InputError(where + " is the same file as an earlier frame's (through a link)");
    }
    paths.push_back(path.string());
  }
  return paths;
}

std::vector<FramePose> ReadFramePoses(const std::string& path) {
  return ParseFramePoses(ReadWholeFile(path, "pose list"), "pose list '" + path + "'");
}

std::string FramePosesToJson(const std::vector<FramePose>& poses) {
  std::string text = "[\n";
  for (const FramePose& f : poses) {
    Json e = {{"file", f.file}};
    if (!f.camera.empty()) e["camera"] = f.camera;
    if (f.depth) {
      e["intrinsics"] = f.depth->intrinsics.ToArray();
      e["depth_scale"] = f.depth->depth_scale_m;
    }
    if (f.time) e["time"] = *f.time;
    if (f.truth) e["true"] = PoseJson(*f.truth);
    e["initial"] = PoseJson(f.initial);
    if (f.covariance) e["covariance"] = CovarianceJson(*f.covariance);
    if (f.estimated) e["estimated"] = PoseJson(*f.estimated);
    if (f.estimated_covariance) e["estimated_covariance"] = CovarianceJson(*f.estimated_covariance);
    if (!f.status.empty()) e["status"] = f.status;
    text += (text.size() > 2 ? ",\n  " : "  ") + e.dump();
  }
  return text + "\n]\n";
}

void WriteFramePoses(const std::string& path, const std::vector<FramePose>& poses) {
  const std::string text = FramePosesToJson(poses);
  WriteFileAtomically(
      path, [&](std::ostream& out) { out << text; }, false);
}

}  // namespace foothold
