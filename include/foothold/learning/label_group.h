#pragma once
/// @file
/// Expert-ordered groups of four candidate footholds (Eq. 23-24) and their JSON Lines file
/// (docs/LEARNING.md, "Label groups"): one group per line,
/// {"leg":"LF","order":[2,0,3,1],"features":[[n],[n],[n],[n]], optional context...}, n the size
/// of the group's feature set ("feature_set", absent: the paper's 11).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/feature_set.h"

namespace foothold {

/// Number of candidates in one labelled group (F_c^4 of Eq. 23).
inline constexpr int kGroupSize = 4;

/// Longest line of a label file [bytes]. A line foothold writes is about 1.5 kB plus the map
/// path (44 features and 8 coordinates of up to 24 characters each); 64 KiB leaves room for long
/// paths and other tools' extra keys, and bounds the memory one bad line can take.
inline constexpr std::size_t kMaxLabelLineBytes = 64 * 1024;

/// One labelled group: four candidates of one leg, their feature vectors (the values of
/// `feature_set`, raw units of docs/FEATURES.md) and the expert's order from best to worst (Eq.
/// 24). Only `leg`, `order` and `features` are required; the optional context lets a group's
/// features be recomputed.
struct LabelGroup {
  /// The leg whose candidates these are.
  Leg leg{Leg::kLF};
  /// Candidate indices (into `features`) from best to worst; a permutation of 0..3.
  std::array<int, kGroupSize> order{0, 1, 2, 3};
  /// The features of `features` (file key "feature_set", written when not the paper's).
  const FeatureSet* feature_set{&FeatureSet::Paper()};
  /// The feature vectors of candidates 0..3, feature_set->size() entries each, raw units.
  std::array<Eigen::VectorXd, kGroupSize> features{
      Eigen::VectorXd::Zero(kFeatureCount), Eigen::VectorXd::Zero(kFeatureCount),
      Eigen::VectorXd::Zero(kFeatureCount), Eigen::VectorXd::Zero(kFeatureCount)};
  /// Where the group was read from, e.g. "label file 'x' line 3" (set by ParseLabelGroups, not
  /// written); empty for groups made in memory.
  std::string origin;

  /// Elevation map the candidates were sampled on (file key "map").
  std::optional<std::string> map_path;
  /// Body centre O_c, world frame [m] (file key "center").
  std::optional<Eigen::Vector2d> p_W_center;
  /// Walking direction D from +x, counter-clockwise [deg] (file key "heading_deg").
  std::optional<double> heading_deg;
  /// Default foothold p_d of `leg`, world frame [m] (file key "default").
  std::optional<Eigen::Vector2d> p_W_default;
  /// Candidate positions p_c, world frame [m], same indexing as `features` (key "candidates").
  std::optional<std::array<Eigen::Vector2d, kGroupSize>> p_W_candidates;
  /// Who ordered the group, e.g. "expert:rules" or "human:NAME" (file key "source").
  std::optional<std::string> source;
  /// Seed of the sampler that drew the group (file key "seed").
  std::optional<std::uint64_t> seed;
};

/// Serialises one group as a JSON object (keys in the order of docs/LEARNING.md; optional keys only
/// when set). Throws InputError if a feature or coordinate is not finite or `order` is not a
/// permutation of 0..3.
nlohmann::ordered_json LabelGroupToJson(const LabelGroup& group);

/// Parses one group. `where` names the input in messages (e.g. "label file 'x' line 3").
/// Throws InputError for: a non-object, a missing or unknown leg, `order` not a permutation of
/// 0..3, an unknown "feature_set", `features` not 4 arrays of one finite number per feature of
/// the set (null and non-numbers included; a missing or extra feature is named), or an optional
/// key of the wrong shape. Unknown keys are ignored.
LabelGroup LabelGroupFromJson(const nlohmann::json& j, std::string_view where);

/// Parses JSON Lines text; blank lines are skipped. `what` names the input in messages. Any bad
/// line throws InputError naming `what` and the 1-based line number; nothing is returned then.
/// Each line is parsed by ParseJson: longer than kMaxLabelLineBytes or nested deeper than
/// kMaxJsonDepth is such an error. Messages quote at most kMaxQuotedChars of a value.
std::vector<LabelGroup> ParseLabelGroups(std::string_view text, std::string_view what);

/// Reads a label file (JSON Lines, see ParseLabelGroups); InputError naming `path` (and the line)
/// if it is missing, unreadable or malformed. An empty file gives no groups.
std::vector<LabelGroup> ReadLabelGroups(const std::string& path);

/// Writes `groups` to `path` atomically, one compact JSON object per line, every set optional
/// field included; numbers in nlohmann's shortest round-trip form. InputError naming `path` and
/// the group index if a group cannot be serialised (nothing is written then).
void WriteLabelGroups(const std::string& path, const std::vector<LabelGroup>& groups);

/// The groups with their feature vectors reduced to the features of `to` (FeatureSet::Project).
/// InputError naming the group's origin (`what` and its index when it has none) and the first
/// feature of `to` its set lacks, when a group's set does not contain `to`.
std::vector<LabelGroup> ProjectGroups(const std::vector<LabelGroup>& groups, const FeatureSet& to,
                                      std::string_view what);

/// The largest feature set every group of `groups` carries (FeatureSet::All order): the groups'
/// common set, the paper set when they differ or `groups` is empty.
const FeatureSet& CommonFeatureSet(const std::vector<LabelGroup>& groups);

/// The groups of `leg` in `groups`, in file order.
std::vector<LabelGroup> GroupsOfLeg(const std::vector<LabelGroup>& groups, Leg leg);

}  // namespace foothold
