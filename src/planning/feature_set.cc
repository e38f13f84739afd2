#include "foothold/planning/feature_set.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"

namespace foothold {
namespace {

template <int kIndex>
double FromXi(const CandidateValues& c) {
  return (*c.xi)(kIndex);
}

double Clearance(const CandidateValues& c) {
  return c.leg->stance_clearance_m;
}
double Margin(const CandidateValues& c) {
  return c.leg->reach_margin_deg;
}
double EdgeAhead(const CandidateValues& c) {
  return c.leg->edge_distance_ahead_m;
}
double Area(const CandidateValues& c) {
  return c.leg->support.area_m2;
}
double ComMargin(const CandidateValues& c) {
  return c.leg->support.com_margin_m;
}
double StanceCollides(const CandidateValues& c) {
  return c.leg->stance_clearance_m < 0.0 ? 1.0 : 0.0;
}
double Unreachable(const CandidateValues& c) {
  return c.leg->reachable ? 0.0 : 1.0;
}
double ShankSweep(const CandidateValues& c) {
  return std::max(0.0, kShankSweepM - c.leg->edge_distance_ahead_m);
}
double DistanceSteps(const CandidateValues& c) {
  return std::floor((*c.xi)(kDistanceIndex) / kDistanceStepM);
}

constexpr FeatureGroup kT = FeatureGroup::kTerrain;
constexpr FeatureGroup kP = FeatureGroup::kPosition;
constexpr FeatureGroup kL = FeatureGroup::kLeg;

// The one list of features (docs/FEATURES.md, "Feature sets"). The first 11 are Eq. 20's, in its
// order; their names are kFeatureNames. The first 16 are the extended set, all of them the rules
// set.
constexpr std::size_t kExtendedCount = 16;
constexpr std::array<FeatureDefinition, 20> kRegistry{{
    {kFeatureNames[0], "1", kT, "lambda_1", "curvature at 2 cm (Eq. 18)", &FromXi<0>},
    {kFeatureNames[1], "deg", kT, "lambda_2", "slope at 2 cm (Eq. 19)", &FromXi<1>},
    {kFeatureNames[2], "deg", kT, "lambda_3", "concavity at 2 cm", &FromXi<2>},
    {kFeatureNames[3], "deg", kT, "lambda_4", "uphill angle at 2 cm", &FromXi<3>},
    {kFeatureNames[4], "1", kT, "lambda_5", "curvature at 5 cm (Eq. 18)", &FromXi<4>},
    {kFeatureNames[5], "deg", kT, "lambda_6", "slope at 5 cm (Eq. 19)", &FromXi<5>},
    {kFeatureNames[6], "deg", kT, "lambda_7", "concavity at 5 cm", &FromXi<6>},
    {kFeatureNames[7], "deg", kT, "lambda_8", "uphill angle at 5 cm", &FromXi<7>},
    {kFeatureNames[8], "m", kP, "lambda_9", "distance to the default foothold", &FromXi<8>},
    {kFeatureNames[9], "m", kP, "lambda_10", "lateral offset (left of D positive)", &FromXi<9>},
    {kFeatureNames[10], "m", kP, "lambda_11", "forward offset along D", &FromXi<10>},
    {"stance_clearance", "m", kL, "", "thigh and shank clearance above the terrain over the stance",
     &Clearance},
    {"reach_margin", "deg", kL, "", "smallest joint margin to the limits over the stance", &Margin},
    {"edge_ahead", "m", kL, "", "distance to the nearest edge or riser ahead along D", &EdgeAhead},
    {"support_area", "m^2", kL, "", "area of the next support triangle", &Area},
    {"support_margin", "m", kL, "", "body centre's margin inside the next support triangle",
     &ComMargin},
    {"stance_collides", "1", kL, "",
     "1 when the leg comes closer to the terrain than the leg check's margin over the stance",
     &StanceCollides},
    {"unreachable", "1", kL, "", "1 when some stance pose is outside the joint limits",
     &Unreachable},
    {"shank_sweep", "m", kL, "",
     "how far a riser ahead reaches into the 10 cm the shank sweeps over in the stance's second "
     "half",
     &ShankSweep},
    {"distance_steps", "1", kP, "", "distance to the default foothold in whole 2 cm steps",
     &DistanceSteps},
}};

std::vector<const FeatureDefinition*> FirstFeatures(std::size_t n) {
  std::vector<const FeatureDefinition*> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(&kRegistry[k]);
  return out;
}

}  // namespace

std::span<const FeatureDefinition> FeatureRegistry() {
  return kRegistry;
}

const FeatureDefinition* FindFeature(std::string_view name) {
  for (const FeatureDefinition& f : kRegistry) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

FeatureSet::FeatureSet(std::string_view name, std::vector<const FeatureDefinition*> features)
    : name_(name), features_(std::move(features)) {
  needs_leg_ = std::any_of(features_.begin(), features_.end(),
                           [](const FeatureDefinition* f) { return f->group == kL; });
}

const FeatureSet& FeatureSet::Paper() {
  static const FeatureSet set("paper", FirstFeatures(kFeatureCount));
  return set;
}

const FeatureSet& FeatureSet::Extended() {
  static const FeatureSet set("extended", FirstFeatures(kExtendedCount));
  return set;
}

const FeatureSet& FeatureSet::Rules() {
  static const FeatureSet set("rules", FirstFeatures(kRegistry.size()));
  return set;
}

std::span<const FeatureSet* const> FeatureSet::All() {
  static const std::array<const FeatureSet*, 3> sets{&Paper(), &Extended(), &Rules()};
  return sets;
}

const FeatureSet& FeatureSet::ByName(std::string_view name, std::string_view option) {
  for (const FeatureSet* s : All()) {
    if (s->name() == name) return *s;
  }
  std::ostringstream out;
  out << option << " must be paper, extended or rules, got '" << name << "'";
  throw UsageError(out.str());
}

const FeatureSet& FeatureSet::FromNames(const std::vector<std::string>& names,
                                        std::string_view where, std::span<const int> lines) {
  const auto at = [&](std::size_t k) {
    std::string s(where);
    if (k < lines.size()) s += " line " + std::to_string(lines[k]);
    return s;
  };
  for (const FeatureSet* s : All()) {
    if (s->names() == names) return *s;
  }
  // The set that agrees with `names` longest; the first position where they part.
  const FeatureSet* best = All()[0];
  std::size_t best_agree = 0;
  for (const FeatureSet* s : All()) {
    std::size_t agree = 0;
    while (agree < names.size() && agree < static_cast<std::size_t>(s->size()) &&
           s->at(static_cast<int>(agree)).name == names[agree]) {
      ++agree;
    }
    const bool longer = agree == best_agree &&
                        names.size() > static_cast<std::size_t>(best->size()) &&
                        s->size() > best->size();
    if (agree > best_agree || longer) {
      best = s;
      best_agree = agree;
    }
  }
  std::ostringstream out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (FindFeature(names[k])) continue;
    out << at(k) << ": feature " << k + 1 << " '" << names[k] << "' is not a known feature";
    if (k == best_agree && k < static_cast<std::size_t>(best->size())) {
      out << " (the " << best->name() << " set has '" << best->at(static_cast<int>(k)).name
          << "' there)";
    } else {
      out << " (docs/FEATURES.md, \"Feature sets\")";
    }
    throw InputError(out.str());
  }
  out << at(std::min(best_agree, names.empty() ? 0 : names.size() - 1))
      << ": the features are in no set's order: ";
  if (best_agree < names.size() && best_agree < static_cast<std::size_t>(best->size())) {
    out << "feature " << best_agree + 1 << " is '" << names[best_agree] << "' where the "
        << best->name() << " set has '" << best->at(static_cast<int>(best_agree)).name << "'";
  } else if (best_agree < names.size()) {
    out << "the " << best->name() << " set ends after " << best->size() << " features, feature "
        << best_agree + 1 << " is '" << names[best_agree] << "'";
  } else {
    out << "the " << best->name() << " set has " << best->size() << " features, only "
        << names.size() << " are listed (feature " << names.size() + 1 << " '"
        << best->at(static_cast<int>(names.size())).name << "' is missing)";
  }
  throw InputError(out.str());
}

std::vector<std::string> FeatureSet::names() const {
  std::vector<std::string> out;
  out.reserve(features_.size());
  for (const FeatureDefinition* f : features_) out.emplace_back(f->name);
  return out;
}

int FeatureSet::IndexOf(std::string_view feature) const {
  for (std::size_t k = 0; k < features_.size(); ++k) {
    if (features_[k]->name == feature) return static_cast<int>(k);
  }
  return -1;
}

bool FeatureSet::Contains(const FeatureSet& other) const {
  for (const FeatureDefinition* f : other.features_) {
    if (IndexOf(f->name) < 0) return false;
  }
  return true;
}

Eigen::VectorXd FeatureSet::Values(const CandidateValues& candidate) const {
  FOOTHOLD_CHECK(candidate.xi != nullptr, "feature values need the 11 features of Eq. 20");
  FOOTHOLD_CHECK(!needs_leg_ || candidate.leg != nullptr,
                 "the " << name_ << " feature set needs the leg features");
  Eigen::VectorXd out(size());
  for (std::size_t k = 0; k < features_.size(); ++k) {
    out(static_cast<Eigen::Index>(k)) = features_[k]->value(candidate);
  }
  return out;
}

Eigen::VectorXd FeatureSet::Project(const Eigen::VectorXd& values, const FeatureSet& to) const {
  FOOTHOLD_CHECK(values.size() == size(), "projecting " << values.size() << " values of the "
                                                        << name_ << " set of " << size());
  if (&to == this) return values;
  FOOTHOLD_CHECK(Contains(to), "the " << name_ << " set lacks features of " << to.name());
  Eigen::VectorXd out(to.size());
  for (int k = 0; k < to.size(); ++k) out(k) = values(IndexOf(to.at(k).name));
  return out;
}

}  // namespace foothold
