#include "foothold/io/recording/tf_buffer.h"

#include <algorithm>
#include <cstdio>

#include "foothold/base/error.h"

namespace foothold {

std::string FormatStamp(std::int64_t stamp_ns) {
  char text[48];
  const std::int64_t s = stamp_ns / 1000000000;
  const std::int64_t ns = stamp_ns % 1000000000;
  std::snprintf(text, sizeof text, "%s%lld.%09lld s", stamp_ns < 0 && s == 0 ? "-" : "",
                static_cast<long long>(s), static_cast<long long>(ns < 0 ? -ns : ns));
  return text;
}

void TfBuffer::Add(const StampedTransform& t, bool is_static, const std::string& where) {
  const std::string what = where + ": the transform " + t.parent + " -> " + t.child;
  auto [it, added] = edges_.try_emplace(t.child);
  Edge& e = it->second;
  if (added) {
    for (const std::string& up : PathToRoot(t.parent)) {
      if (up == t.child) {
        edges_.erase(it);
        throw InputError(what + " makes '" + t.child + "' its own ancestor");
      }
    }
    e.parent = t.parent;
    e.is_static = is_static;
    ++frames_[t.parent];
    ++frames_[t.child];
  } else if (e.parent != t.parent) {
    throw InputError(what + " gives '" + t.child + "' a second parent; it was '" + e.parent +
                     "' (TF keeps one parent a frame)");
  } else if (e.is_static != is_static) {
    throw InputError(what + " is " + (is_static ? "static" : "dynamic") + ", but '" + t.child +
                     "' had " + (is_static ? "dynamic" : "static") + " transforms before");
  }
  ++transforms_;
  if (is_static) {
    e.samples.assign(1, {t.stamp_ns, t.parent_from_child});
    return;
  }
  auto pos = std::lower_bound(e.samples.begin(), e.samples.end(), t.stamp_ns,
                              [](const auto& s, std::int64_t x) { return s.first < x; });
  if (pos != e.samples.end() && pos->first == t.stamp_ns) {
    pos->second = t.parent_from_child;
  } else {
    e.samples.insert(pos, {t.stamp_ns, t.parent_from_child});
  }
}

bool TfBuffer::HasFrame(const std::string& frame) const {
  return frames_.count(frame) > 0;
}

std::vector<std::string> TfBuffer::Frames() const {
  std::vector<std::string> out;
  for (const auto& [name, n] : frames_) out.push_back(name);
  return out;
}

std::vector<std::string> TfBuffer::PathToRoot(const std::string& frame) const {
  std::vector<std::string> path{frame};
  for (auto it = edges_.find(frame); it != edges_.end(); it = edges_.find(it->second.parent)) {
    path.push_back(it->second.parent);
  }
  return path;
}

bool TfBuffer::EdgeAt(const std::string& child, std::int64_t stamp_ns, Eigen::Isometry3d* out,
                      std::string* problem) const {
  const Edge& e = edges_.at(child);
  if (e.is_static) {
    *out = e.samples.front().second;
    return true;
  }
  const auto& s = e.samples;
  const auto after = std::lower_bound(s.begin(), s.end(), stamp_ns,
                                      [](const auto& x, std::int64_t t) { return x.first < t; });
  if (after != s.end() && after->first == stamp_ns) {
    *out = after->second;
    return true;
  }
  if (after == s.begin() || after == s.end()) {
    *problem = "the transform " + e.parent + " -> " + child + " is known from " +
               FormatStamp(s.front().first) + " to " + FormatStamp(s.back().first) + " (" +
               std::to_string(s.size()) + " samples), not at " + FormatStamp(stamp_ns) +
               " (TF does not extrapolate)";
    return false;
  }
  const auto before = after - 1;
  const double w = static_cast<double>(stamp_ns - before->first) /
                   static_cast<double>(after->first - before->first);
  const Eigen::Quaterniond q0(before->second.linear()), q1(after->second.linear());
  out->linear() = q0.slerp(w, q1).toRotationMatrix();
  out->translation() = (1 - w) * before->second.translation() + w * after->second.translation();
  return true;
}

TfLookup TfBuffer::Lookup(const std::string& target_in, const std::string& source_in,
                          std::int64_t stamp_ns) const {
  const std::string target = NormalizeFrameId(target_in), source = NormalizeFrameId(source_in);
  TfLookup r;
  if (target == source) return r;
  for (const std::string& f : {target, source}) {
    if (!HasFrame(f)) {
      r.status = TfLookup::Status::kUnknownFrame;
      r.problem = "TF never names the frame '" + f + "' (" + std::to_string(frames_.size()) +
                  " frames, " + std::to_string(transforms_) + " transforms)";
      return r;
    }
  }
  const std::vector<std::string> up_s = PathToRoot(source), up_t = PathToRoot(target);
  // The lowest common ancestor: the first frame of source's path on target's path.
  std::size_t is = 0, it = up_t.size();
  for (; is < up_s.size(); ++is) {
    it = static_cast<std::size_t>(std::find(up_t.begin(), up_t.end(), up_s[is]) - up_t.begin());
    if (it < up_t.size()) break;
  }
  if (is == up_s.size()) {
    r.status = TfLookup::Status::kNotConnected;
    r.problem = "TF never connects them: '" + source + "' lies in the tree of '" + up_s.back() +
                "', '" + target + "' in the tree of '" + up_t.back() + "'";
    return r;
  }
  Eigen::Isometry3d ancestor_from_source = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d ancestor_from_target = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d step;
  for (std::size_t k = is; k-- > 0;) {  // from the ancestor down to the source
    if (!EdgeAt(up_s[k], stamp_ns, &step, &r.problem)) break;
    ancestor_from_source = ancestor_from_source * step;
  }
  for (std::size_t k = it; r.problem.empty() && k-- > 0;) {
    if (!EdgeAt(up_t[k], stamp_ns, &step, &r.problem)) break;
    ancestor_from_target = ancestor_from_target * step;
  }
  if (!r.problem.empty()) {
    r.status = TfLookup::Status::kOutOfRange;
    return r;
  }
  r.target_from_source = ancestor_from_target.inverse() * ancestor_from_source;
  return r;
}

}  // namespace foothold
