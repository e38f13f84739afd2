#include "foothold/io/frame_poses.h"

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

PoseArray ParsePose(const Json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 6) {
    throw InputError(where +
                     ": a pose is an array of 6 numbers [x, y, z, roll_deg, pitch_deg, "
                     "yaw_deg]");
  }
  PoseArray out{};
  for (std::size_t k = 0; k < 6; ++k) {
    if (!value[k].is_number() || !std::isfinite(value[k].get<double>())) {
      throw InputError(where + ": element " + std::to_string(k) + " is not a finite number");
    }
    out[k] = value[k].get<double>();
  }
  return out;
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

FramePose ParseEntry(const Json& entry, const std::string& what, std::size_t index) {
  if (!entry.is_object()) throw InputError(Where(what, index, "") + ": must be an object");
  FramePose out;
  bool has_file = false, has_initial = false;
  for (const auto& [key, value] : entry.items()) {
    const std::string where = Where(what, index, key);
    if (key == "file") {
      out.file = ParseString(value, where);
      RequireInsideFolder(out.file, where);
      has_file = true;
    } else if (key == "camera") {
      out.camera = ParseString(value, where);
    } else if (key == "true") {
      out.truth = ParsePose(value, where);
    } else if (key == "initial") {
      out.initial = ParsePose(value, where);
      has_initial = true;
    } else if (key == "estimated") {
      out.estimated = ParsePose(value, where);
    } else if (key == "status") {
      out.status = ParseString(value, where);
    } else {
      throw InputError(where +
                       ": unknown key (expected file, camera, true, initial, estimated, "
                       "status)");
    }
  }
  if (!has_file) throw InputError(Where(what, index, "file") + ": missing");
  if (!has_initial) throw InputError(Where(what, index, "initial") + ": missing");
  return out;
}

Json PoseJson(const PoseArray& a) {
  return Json(std::vector<double>(a.begin(), a.end()));
}

}  // namespace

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
    // "f.pcd", "./f.pcd" and ".//f.pcd" are one file (links are compared by FrameFolderFiles).
    const std::string normal = std::filesystem::path(out.back().file).lexically_normal().string();
    if (!files.insert(normal).second) {
      throw InputError(Where(what, k, "file") + ": '" + QuoteForMessage(out.back().file) +
                       "' is listed twice");
    }
    if (out.back().camera != out.front().camera) {
      throw InputError(Where(what, k, "camera") + ": '" + QuoteForMessage(out.back().camera) +
                       "' differs from frame 0's '" + QuoteForMessage(out.front().camera) +
                       "' (a missing camera is ''); frames of different cameras cannot be mapped "
                       "together");
    }
  }
  return out;
}

std::vector<std::string> FrameFolderFiles(const std::string& dir,
                                          const std::vector<FramePose>& poses) {
  namespace fs = std::filesystem;
  const std::string what = "pose list '" + (fs::path(dir) / "poses.json").string() + "'";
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
    if (f.truth) e["true"] = PoseJson(*f.truth);
    e["initial"] = PoseJson(f.initial);
    if (f.estimated) e["estimated"] = PoseJson(*f.estimated);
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
