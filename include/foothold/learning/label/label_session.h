#pragma once
/// @file
/// A human labelling session (Section 5.1): the expert is shown the unordered training groups of
/// `foothold expert` one at a time (the same random poses and candidates for the same seed,
/// GenerateTrainingGroups), orders each group's four candidates from best to worst, and every
/// accepted group is appended to the label file (docs/LEARNING.md) with source "human:NAME". The
/// file is rewritten atomically after every accepted group, so it is valid at every moment. An
/// existing file is read (and validated) first and kept verbatim; the session resumes after the
/// last group of the file that came from the same sequence. docs/LABEL.md.
///
/// The session is single-threaded; LabelServer serialises the requests of the page.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/leg.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/training_groups.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// What a labelling session shows and where it writes.
struct LabelSessionOptions {
  /// The sampler: seed, heading range, candidate pool, candidate rectangle. groups_per_leg is
  /// ignored: the session draws as many poses as the expert needs, in the order
  /// GenerateTrainingGroups draws them (a prefix of its sequence for any count).
  TrainingGroupOptions groups;
  /// Offer only this leg's groups; all legs (LF, RF, LB, RB of each pose in turn) when empty.
  std::optional<Leg> leg;
  /// Stop once this many new groups are saved; no target when empty.
  std::optional<int> target_groups;
  /// Map file recorded in every label ("map"); also names the map in messages.
  std::string map_path;
  /// Label file (JSON Lines, docs/LEARNING.md) to append to.
  std::string labels_path;
  /// The expert's name; labels carry source "human:NAME". 1 to 64 characters of [A-Za-z0-9._-].
  std::string expert_name{"anonymous"};
  /// The feature vectors the labels carry (default `extended`: trains either set).
  const FeatureSet* features{&FeatureSet::Extended()};
  /// Where POST /api/train writes the weights it learns (label_training.h); empty: training off.
  std::string weights_path;

  /// Throws InputError naming the bad option (target < 1, a bad name, empty paths, and the
  /// nested sampler options).
  void Validate() const;
};

/// Why a session ended.
enum class LabelStopReason {
  kRunning,  ///< Not ended.
  kTarget,   ///< target_groups new groups were saved.
  kFinish,   ///< The expert pressed "finish" (POST /api/finish).
  kStopped,  ///< Stopped from outside (SIGINT/SIGTERM, LabelServer::Stop).
};

/// The names of the LabelStopReason values, one per value, in the order messages list them.
inline constexpr EnumNameTable<LabelStopReason, 4> kLabelStopReasonNames{
    {{LabelStopReason::kRunning, "running"},
     {LabelStopReason::kTarget, "target"},
     {LabelStopReason::kFinish, "finish"},
     {LabelStopReason::kStopped, "interrupted"}}};

/// "running", "target", "finish" or "interrupted" (kStopped).
std::string_view LabelStopReasonName(LabelStopReason reason);

/// Counts of a session.
struct LabelSessionSummary {
  int existing{0};          ///< Groups in the label file when the session started.
  int existing_matched{0};  ///< Of those, found in this session's group sequence (resumed past).
  int resumed_at{0};        ///< Sequence index of the first group offered.
  int saved{0};             ///< New groups saved in this session.
  int skipped{0};           ///< Groups the expert skipped.
  PerLeg<int> saved_per_leg{};  ///< New groups of each leg.
  LabelStopReason stop_reason{LabelStopReason::kRunning};
  TrainingGroupStats sampling;  ///< Of the sequence drawn so far (cells_invalid: never offered).
  int sequence_drawn{0};        ///< Groups of the sequence drawn so far.
};

namespace internal {

/// The group sequence of GenerateTrainingGroups(model, map, options) for a growing number of
/// poses: entry k is the same group whatever the number of poses drawn (the sampler draws
/// poses one after the other from one seeded stream).
class TrainingGroupSequence {
 public:
  /// Keeps references to `model`, `map` and `features`; they must outlive the sequence.
  TrainingGroupSequence(const RobotModel& model, const ElevationMap& map,
                        const FeatureMap& features, const TrainingGroupOptions& options);
  /// Group k (drawing more poses when needed). Throws InputError when the map cannot host the
  /// robot (GenerateTrainingGroups).
  const TrainingGroup& at(int k);
  /// Groups drawn so far.
  int drawn() const { return static_cast<int>(groups_.size()); }
  /// Sampling statistics of the groups drawn so far.
  const TrainingGroupStats& stats() const { return stats_; }

 private:
  void DrawPoses(int poses);

  const RobotModel& model_;
  const ElevationMap& map_;
  const FeatureMap& features_;
  TrainingGroupOptions options_;
  std::vector<TrainingGroup> groups_;
  TrainingGroupStats stats_;
};

/// An exclusive lock on a label file, so that two sessions never write one file (each would
/// rewrite it without the other's labels): flock(2) on the file PATH.lock beside it, created if
/// missing. The kernel releases the lock when the process ends, also when it is killed; a
/// stale PATH.lock file is harmless (it is locked again) and is removed at a clean release.
class LabelFileLock {
 public:
  /// Takes the lock without waiting.
  /// @throws InputError naming `labels_path` when another process holds it ("in use"), or when
  ///   the lock file cannot be created.
  explicit LabelFileLock(const std::string& labels_path);
  ~LabelFileLock();
  LabelFileLock(const LabelFileLock&) = delete;
  LabelFileLock& operator=(const LabelFileLock&) = delete;

  /// The lock file: `labels_path` + ".lock".
  const std::string& lock_path() const { return lock_path_; }

 private:
  std::string lock_path_;
  int fd_{-1};
};

/// True when `label` records the pose and candidates of `group` (leg, centre, heading,
/// candidates equal within 1e-9 m / 1e-9 deg).
bool LabelMatchesGroup(const LabelGroup& label, const TrainingGroup& group);

}  // namespace internal

/// One labelling session. Construction locks the label file (internal::LabelFileLock, held for
/// the session's lifetime), reads it (if present), finds where to resume and writes the file once
/// (the existing text verbatim; a new file is written and removed again), so a bad, unwritable or
/// busy output fails before the page is served. A new file appears with the first saved group: a
/// session that saves nothing leaves no label file.
class LabelSession {
 public:
  /// @throws InputError for bad options, a label file in use by another session (naming it), a
  ///   malformed label file (naming it and the line), an unwritable output, or a map that cannot
  ///   host the robot (naming the map).
  LabelSession(const RobotModel& model, ElevationMap map, LabelSessionOptions options);

  LabelSession(const LabelSession&) = delete;
  LabelSession& operator=(const LabelSession&) = delete;

  /// True once the session ended (target reached, finish or Stop()).
  bool done() const { return summary_.stop_reason != LabelStopReason::kRunning; }
  /// Sequence index of the group on offer; precondition !done().
  int current_id() const;
  /// The group on offer; precondition !done() (checked).
  const TrainingGroup& current();

  /// Accepts the expert's order (candidate indices best first) for group `group_id`: appends
  /// the label and rewrites the file atomically, then moves to the next group.
  /// @returns the label written.
  /// @throws InputError (nothing written, the group stays on offer) when the session has ended,
  ///   `group_id` is not the group on offer, `order` is not a permutation of 0..3, or the file
  ///   cannot be written.
  LabelGroup Submit(int group_id, const std::vector<int>& order);
  /// Skips group `group_id` (nothing is written). InputError as Submit for a stale id.
  void Skip(int group_id);
  /// Ends the session at the expert's request.
  void Finish();
  /// Ends the session from outside (a signal); does nothing once ended.
  void Stop();

  /// Counts so far.
  const LabelSessionSummary& summary() const { return summary_; }
  const LabelSessionOptions& options() const { return options_; }
  const RobotModel& model() const { return model_; }
  const ElevationMap& map() const { return map_; }
  const FeatureMap& features() const { return features_; }
  /// Source recorded in the labels: "human:NAME".
  std::string source() const { return "human:" + options_.expert_name; }

 private:
  void RequireCurrent(int group_id, std::string_view what) const;
  void Advance(int from);
  void WriteLabels() const;

  RobotModel model_;
  ElevationMap map_;
  LabelSessionOptions options_;
  internal::LabelFileLock lock_;  // before the features: a busy file fails at once
  FeatureMap features_;
  internal::TrainingGroupSequence sequence_;
  std::string existing_text_;      // the label file as read, kept verbatim
  std::vector<int> matched_;       // sequence indices of the file's groups, sorted
  std::vector<LabelGroup> added_;  // this session's labels, in order
  int current_{0};                 // sequence index on offer
  LabelSessionSummary summary_;
};

}  // namespace foothold
