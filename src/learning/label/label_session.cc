#include "foothold/learning/label/label_session.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/json_parse.h"

namespace foothold {
namespace {

// Poses drawn the first time; the sequence doubles from there.
constexpr int kFirstPoses = 16;

// The file's groups that came from this seed are searched for in the first
// kSearchGroupsPerLabel * n + kSearchExtraGroups groups of the sequence (n such groups): an
// expert who skipped every other group of one leg's groups got that far (ours).
constexpr int kSearchGroupsPerLabel = 8;
constexpr int kSearchExtraGroups = 400;

bool ValidExpertName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

std::string OrderText(const std::vector<int>& order) {
  std::ostringstream out;
  out << "[";
  for (std::size_t k = 0; k < order.size(); ++k) out << (k ? ", " : "") << order[k];
  out << "]";
  return out.str();
}

const LabelSessionOptions& Validated(const LabelSessionOptions& options) {
  options.Validate();
  return options;
}

}  // namespace

std::string_view LabelStopReasonName(LabelStopReason reason) {
  return EnumName(kLabelStopReasonNames, reason).value_or("unknown");
}

void LabelSessionOptions::Validate() const {
  TrainingGroupOptions sampler = groups;
  sampler.groups_per_leg = 1;  // ignored by the session
  sampler.Validate();
  if (target_groups && *target_groups < 1) {
    throw UsageError("--groups: the number of groups to label must be at least 1, got " +
                     std::to_string(*target_groups));
  }
  if (!ValidExpertName(expert_name)) {
    throw UsageError(
        "--name: the expert's name must be 1 to 64 characters of A-Z, a-z, 0-9, "
        "'.', '_' or '-', got '" +
        expert_name + "'");
  }
  if (map_path.empty()) throw UsageError("MAP: the map path is empty");
  if (labels_path.empty()) throw UsageError("-o: the label file path is empty");
}

namespace internal {

TrainingGroupSequence::TrainingGroupSequence(const RobotModel& model, const ElevationMap& map,
                                             const FeatureMap& features,
                                             const TrainingGroupOptions& options)
    : model_(model), map_(map), features_(features), options_(options) {}

void TrainingGroupSequence::DrawPoses(int poses) {
  TrainingGroupOptions o = options_;
  o.groups_per_leg = poses;
  TrainingGroupSet set = GenerateTrainingGroups(model_, map_, o, &features_);
  // A prefix property of the sampler: the groups drawn before are drawn again, unchanged.
  FOOTHOLD_CHECK(set.groups.size() >= groups_.size(), "the sequence shrank");
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    FOOTHOLD_CHECK(set.groups[k].pose.p_W_center == groups_[k].pose.p_W_center &&
                       set.groups[k].cells == groups_[k].cells,
                   "group " << k << " changed when more poses were drawn");
  }
  groups_ = std::move(set.groups);
  stats_ = set.stats;
}

const TrainingGroup& TrainingGroupSequence::at(int k) {
  FOOTHOLD_CHECK(k >= 0, "negative group index " << k);
  while (k >= drawn()) {
    const int poses = drawn() / 4;
    DrawPoses(std::max(kFirstPoses, std::max(2 * poses, k / 4 + 1)));
  }
  return groups_[static_cast<std::size_t>(k)];
}

LabelFileLock::LabelFileLock(const std::string& labels_path) : lock_path_(labels_path + ".lock") {
  // A holder that releases removes the file; whoever locked the removed file tries again on the
  // new one, so two processes never both hold "the" lock file.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw InputError("label file '" + labels_path + "': cannot create its lock file '" +
                       lock_path_ + "' (" + std::strerror(errno) + ")");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      throw InputError("label file '" + labels_path +
                       "' is in use by another foothold label (it holds '" + lock_path_ +
                       "'); stop that one or choose another -o");
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      fd_ = fd;
      return;
    }
    ::close(fd);  // the file was removed by its last holder: lock the new one
  }
  throw InputError("label file '" + labels_path + "': its lock file '" + lock_path_ +
                   "' keeps being replaced");
}

LabelFileLock::~LabelFileLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still held, see the constructor
  ::close(fd_);
}

bool LabelMatchesGroup(const LabelGroup& label, const TrainingGroup& group) {
  constexpr double kTolerance = 1e-9;
  if (label.leg != group.leg || !label.p_W_center || !label.heading_deg || !label.p_W_candidates) {
    return false;
  }
  if ((*label.p_W_center - group.pose.p_W_center).cwiseAbs().maxCoeff() > kTolerance) return false;
  if (std::abs(*label.heading_deg - RadToDeg(group.pose.heading_rad)) > kTolerance) return false;
  for (std::size_t k = 0; k < group.p_W_candidates.size(); ++k) {
    if (((*label.p_W_candidates)[k] - group.p_W_candidates[k]).cwiseAbs().maxCoeff() > kTolerance) {
      return false;
    }
  }
  return true;
}

}  // namespace internal

LabelSession::LabelSession(const RobotModel& model, ElevationMap map, LabelSessionOptions options)
    : model_(model),
      map_(std::move(map)),
      options_(Validated(options)),
      lock_(options_.labels_path),
      features_(ComputeFeatureMapFast(map_, options_.groups.selection.features)),
      sequence_(model_, map_, features_, options_.groups) {
  model_.Validate();
  // The existing file: validated, then kept verbatim (unknown keys of other tools survive).
  std::vector<LabelGroup> existing;
  std::error_code ec;
  const bool file_existed = std::filesystem::exists(options_.labels_path, ec);
  if (file_existed) {
    existing = ReadLabelGroups(options_.labels_path);
    existing_text_ = ReadWholeFile(options_.labels_path, "label file");
    if (!existing_text_.empty() && existing_text_.back() != '\n') existing_text_ += '\n';
  }
  summary_.existing = static_cast<int>(existing.size());

  // Resume: find the file's groups of this seed in the sequence and continue after the last.
  try {
    std::vector<const LabelGroup*> candidates;
    for (const LabelGroup& g : existing) {
      if (g.seed == options_.groups.seed && g.p_W_center && g.heading_deg && g.p_W_candidates) {
        candidates.push_back(&g);
      }
    }
    const int search =
        candidates.empty()
            ? 0
            : kSearchGroupsPerLabel * static_cast<int>(candidates.size()) + kSearchExtraGroups;
    std::vector<bool> found(candidates.size(), false);
    std::size_t left = candidates.size();
    for (int k = 0; k < search && left > 0; ++k) {
      const TrainingGroup& group = sequence_.at(k);
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (!found[c] && internal::LabelMatchesGroup(*candidates[c], group)) {
          found[c] = true;
          --left;
          matched_.push_back(k);
          break;
        }
      }
    }
    std::sort(matched_.begin(), matched_.end());
    summary_.existing_matched = static_cast<int>(matched_.size());
    Advance(matched_.empty() ? 0 : matched_.back() + 1);
  } catch (const InputError& e) {
    throw InputError("map '" + options_.map_path + "': " + e.what());
  }
  summary_.resumed_at = current_;
  // Written once now, so an unwritable output fails before anything is shown. A new file is
  // removed again: a session that saves nothing leaves no (empty, for `train` invalid) file.
  WriteLabels();
  if (!file_existed) std::filesystem::remove(options_.labels_path, ec);
}

void LabelSession::Advance(int from) {
  for (int k = from;; ++k) {
    const TrainingGroup& group = sequence_.at(k);
    if (options_.leg && group.leg != *options_.leg) continue;
    if (std::binary_search(matched_.begin(), matched_.end(), k)) continue;
    for (const FeatureVector& xi : group.features) {
      FOOTHOLD_CHECK(xi.allFinite(), "group " << k << " offers a candidate with invalid features");
    }
    current_ = k;
    summary_.sampling = sequence_.stats();
    summary_.sequence_drawn = sequence_.drawn();
    return;
  }
}

int LabelSession::current_id() const {
  FOOTHOLD_CHECK(!done(), "the session has ended");
  return current_;
}

const TrainingGroup& LabelSession::current() {
  FOOTHOLD_CHECK(!done(), "the session has ended");
  return sequence_.at(current_);
}

void LabelSession::RequireCurrent(int group_id, std::string_view what) const {
  if (done()) {
    throw InputError("the labelling session has ended (" +
                     std::string(LabelStopReasonName(summary_.stop_reason)) + "); " +
                     std::string(what) + " is not accepted");
  }
  if (group_id != current_) {
    throw InputError("group_id " + std::to_string(group_id) + " is not the group on offer (" +
                     std::to_string(current_) + "); reload the page");
  }
}

LabelGroup LabelSession::Submit(int group_id, const std::vector<int>& order) {
  RequireCurrent(group_id, "an order");
  std::array<int, kGroupSize> permutation{};
  std::array<bool, kGroupSize> seen{};
  bool ok = order.size() == static_cast<std::size_t>(kGroupSize);
  for (std::size_t k = 0; ok && k < order.size(); ++k) {
    const int c = order[k];
    ok = c >= 0 && c < kGroupSize && !seen[static_cast<std::size_t>(c)];
    if (ok) {
      seen[static_cast<std::size_t>(c)] = true;
      permutation[k] = c;
    }
  }
  if (!ok) {
    throw InputError(
        "order must list the candidates 0, 1, 2, 3 once each from best to worst, got " +
        QuoteForMessage(OrderText(order)));
  }
  const TrainingGroup& group = sequence_.at(current_);
  LabelGroup label = ToLabelGroup(group, permutation, options_.map_path, source(),
                                  options_.groups.seed, *options_.features);
  added_.push_back(label);
  try {
    WriteLabels();
  } catch (...) {
    added_.pop_back();  // the group stays on offer; the file holds what it held
    throw;
  }
  ++summary_.saved;
  ++summary_.saved_per_leg[group.leg];
  if (options_.target_groups && summary_.saved >= *options_.target_groups) {
    summary_.stop_reason = LabelStopReason::kTarget;
  } else {
    try {
      Advance(current_ + 1);
    } catch (const InputError&) {
      summary_.stop_reason = LabelStopReason::kStopped;  // saved, but nothing left to offer
      throw;
    }
  }
  return label;
}

void LabelSession::Skip(int group_id) {
  RequireCurrent(group_id, "a skip");
  ++summary_.skipped;
  Advance(current_ + 1);
}

void LabelSession::Finish() {
  if (!done()) summary_.stop_reason = LabelStopReason::kFinish;
}

void LabelSession::Stop() {
  if (!done()) summary_.stop_reason = LabelStopReason::kStopped;
}

void LabelSession::WriteLabels() const {
  std::string text = existing_text_;
  for (std::size_t k = 0; k < added_.size(); ++k) {
    try {
      text += LabelGroupToJson(added_[k]).dump();  // the line format of WriteLabelGroups
    } catch (const InputError& e) {
      throw InputError("cannot write label file '" + options_.labels_path + "': new group " +
                       std::to_string(k) + ": " + e.what());
    }
    text += '\n';
  }
  try {
    WriteFileAtomically(options_.labels_path, [&](std::ostream& out) { out << text; });
  } catch (const InputError& e) {
    throw InputError("label file '" + options_.labels_path + "': " + e.what());
  }
}

}  // namespace foothold
