// The only translation unit that includes dlib (its headers are slow to compile).
#include "foothold/learning/ranking_svm.h"

#include <dlib/svm.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"

namespace foothold {
namespace {

using Sample = dlib::matrix<double, 0, 1>;
using Kernel = dlib::linear_kernel<Sample>;

// z = (xi - mean) / scale, with constant features set to 0.
Sample Standardise(const Eigen::VectorXd& xi, const FeatureStandardisation& s) {
  Sample z(xi.size());
  for (Eigen::Index k = 0; k < xi.size(); ++k) {
    z(k) = s.constant[static_cast<std::size_t>(k)] ? 0.0 : (xi(k) - s.mean(k)) / s.scale(k);
  }
  return z;
}

// Subset of `groups` by index.
std::vector<LabelGroup> Select(const std::vector<LabelGroup>& groups, const std::vector<int>& idx) {
  std::vector<LabelGroup> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(groups[static_cast<std::size_t>(i)]);
  return out;
}

// Pairwise accuracy of `w` on `groups` (any leg), in [0, 1].
double Accuracy(const std::vector<LabelGroup>& groups, const WeightVector& w) {
  int correct = 0;
  for (const auto& g : groups) correct += CorrectPairs(g, w);
  return static_cast<double>(correct) / static_cast<double>(kPairsPerGroup * groups.size());
}

void ValidateOptions(const RankingSvmOptions& options) {
  if (options.folds < 2) {
    throw InputError("--folds must be at least 2, got " + std::to_string(options.folds));
  }
  if (options.c_grid.empty()) throw UsageError("the C grid (--c-grid) is empty");
  if (options.c_grid.size() > kMaxSvmCGridSize) {
    throw UsageError("the C grid (--c-grid) holds " + std::to_string(options.c_grid.size()) +
                     " values, more than the limit of " + std::to_string(kMaxSvmCGridSize));
  }
  for (double c : options.c_grid) {
    if (!(c >= kMinSvmC && c <= kMaxSvmC)) {
      std::ostringstream msg;
      msg << "the C grid (--c-grid) holds " << c << "; every C must lie in [" << kMinSvmC << ", "
          << kMaxSvmC << "] (the solver's time grows with C)";
      throw UsageError(msg.str());
    }
  }
  if (options.min_groups < 1) {
    throw InputError("the minimum group count must be at least 1, got " +
                     std::to_string(options.min_groups));
  }
  if (!(options.epsilon > 0.0)) throw InputError("the SVM epsilon must be > 0");
}

}  // namespace

FeatureStandardisation FeatureStandardisation::Fit(const std::vector<LabelGroup>& groups) {
  FOOTHOLD_CHECK(!groups.empty(), "standardisation needs at least one group");
  const FeatureSet* set = groups.front().feature_set;
  for (const auto& g : groups) {
    FOOTHOLD_CHECK(g.feature_set == set, "groups of the " << set->name() << " and the "
                                                          << g.feature_set->name() << " sets");
  }
  const int m = set->size();
  FeatureStandardisation s;
  s.scale = WeightVector::Ones(m);
  s.constant.assign(static_cast<std::size_t>(m), false);
  const double n = static_cast<double>(kGroupSize * groups.size());
  WeightVector sum = WeightVector::Zero(m);
  for (const auto& g : groups) {
    for (const auto& xi : g.features) sum += xi;
  }
  s.mean = sum / n;
  // Two-pass variance: robust to large means (angles near 90 degrees).
  WeightVector sq = WeightVector::Zero(m);
  for (const auto& g : groups) {
    for (const auto& xi : g.features) sq += (xi - s.mean).cwiseAbs2();
  }
  for (int k = 0; k < m; ++k) {
    const double sd = std::sqrt(sq(k) / n);
    const bool constant = sd == 0.0 || sd <= 1e-12 * std::abs(s.mean(k));
    s.constant[static_cast<std::size_t>(k)] = constant;
    s.scale(k) = constant ? 1.0 : sd;
  }
  return s;
}

RankingFit FitRankingSvm(const std::vector<LabelGroup>& groups, double c,
                         const RankingSvmOptions& options) {
  FOOTHOLD_CHECK(!groups.empty(), "ranking SVM needs at least one group");
  FOOTHOLD_CHECK(c > 0.0 && std::isfinite(c), "C must be > 0, got " << c);
  RankingFit fit;
  fit.standardisation = FeatureStandardisation::Fit(groups);
  const FeatureStandardisation& s = fit.standardisation;
  const int m = static_cast<int>(s.mean.size());
  fit.weights = WeightVector::Zero(m);
  fit.standardised_weights = WeightVector::Zero(m);
  if (std::all_of(s.constant.begin(), s.constant.end(), [](bool b) { return b; })) {
    return fit;  // nothing varies: every weight is 0
  }

  // One ranking_pair per rank position k of a group: the candidate at rank k is "relevant"
  // against every candidate ranked below it. Over k = 0..2 this is exactly the 6 ordered pairs
  // of the group (3 + 2 + 1), each counted once in dlib's pairwise hinge loss.
  std::vector<dlib::ranking_pair<Sample>> pairs;
  pairs.reserve(3 * groups.size());
  for (const auto& g : groups) {
    std::array<Sample, kGroupSize> z;
    for (int i = 0; i < kGroupSize; ++i) {
      z[static_cast<std::size_t>(i)] = Standardise(g.features[static_cast<std::size_t>(i)], s);
    }
    for (int k = 0; k + 1 < kGroupSize; ++k) {
      dlib::ranking_pair<Sample> p;
      p.relevant.push_back(z[static_cast<std::size_t>(g.order[static_cast<std::size_t>(k)])]);
      for (int m = k + 1; m < kGroupSize; ++m) {
        p.nonrelevant.push_back(z[static_cast<std::size_t>(g.order[static_cast<std::size_t>(m)])]);
      }
      pairs.push_back(std::move(p));
    }
  }

  dlib::svm_rank_trainer<Kernel> trainer;
  trainer.set_c(c);
  trainer.set_epsilon(options.epsilon);
  trainer.set_max_iterations(options.max_iterations);
  const dlib::decision_function<Kernel> df = trainer.train(pairs);
  // Linear kernel: score(z) = basis_vectors(0) . z (alpha(0) == 1); the offset b drops out of
  // every comparison.
  const Sample& v = df.basis_vectors(0);
  for (int k = 0; k < m; ++k) {
    if (s.constant[static_cast<std::size_t>(k)]) continue;
    // dlib ranks higher scores first; the cost is lower for better footholds: cost = -score.
    fit.standardised_weights(k) = -df.alpha(0) * v(k);
    fit.weights(k) = fit.standardised_weights(k) / s.scale(k);
  }
  return fit;
}

std::vector<std::vector<int>> MakeGroupFolds(int group_count, int folds, std::uint64_t seed) {
  FOOTHOLD_CHECK(folds >= 2 && folds <= group_count,
                 "need 2 <= folds <= groups, got folds " << folds << " groups " << group_count);
  std::vector<int> idx(static_cast<std::size_t>(group_count));
  for (int i = 0; i < group_count; ++i) idx[static_cast<std::size_t>(i)] = i;
  DeterministicRandom rng(seed);
  // Fisher-Yates with a plain modulo: std::shuffle and std::uniform_int_distribution are
  // implementation-defined, this is not (the modulo bias is below 1e-16 for 64-bit draws).
  for (int i = group_count - 1; i > 0; --i) {
    const auto j =
        static_cast<std::size_t>(rng.UniformIndexModulo(static_cast<std::uint64_t>(i + 1)));
    std::swap(idx[static_cast<std::size_t>(i)], idx[j]);
  }
  std::vector<std::vector<int>> out(static_cast<std::size_t>(folds));
  for (int p = 0; p < group_count; ++p) {
    out[static_cast<std::size_t>(p % folds)].push_back(idx[static_cast<std::size_t>(p)]);
  }
  for (auto& f : out) std::sort(f.begin(), f.end());
  return out;
}

void SummariseFolds(const std::vector<double>& fold_accuracy, double* mean, double* std) {
  FOOTHOLD_CHECK(fold_accuracy.size() >= 2, "a cross-validation has at least two folds");
  const double k = static_cast<double>(fold_accuracy.size());
  double sum = 0.0;
  for (double a : fold_accuracy) sum += a;
  *mean = sum / k;
  double sq = 0.0;
  for (double a : fold_accuracy) sq += (a - *mean) * (a - *mean);
  *std = std::sqrt(sq / (k - 1.0));
}

std::vector<CrossValidationPoint> CrossValidateRankingSvm(const std::vector<LabelGroup>& groups,
                                                          const RankingSvmOptions& options) {
  const int n = static_cast<int>(groups.size());
  const auto folds = MakeGroupFolds(n, options.folds, options.seed);
  // Training and held-out sets per fold, built once for every C.
  std::vector<std::vector<LabelGroup>> train_sets, test_sets;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    std::vector<int> train_idx;
    for (std::size_t other = 0; other < folds.size(); ++other) {
      if (other != f) train_idx.insert(train_idx.end(), folds[other].begin(), folds[other].end());
    }
    train_sets.push_back(Select(groups, train_idx));
    test_sets.push_back(Select(groups, folds[f]));
  }
  std::vector<CrossValidationPoint> points;
  ProgressCounter progress(options.progress, "cross-validating",
                           options.c_grid.size() * folds.size());
  for (double c : options.c_grid) {
    CrossValidationPoint p;
    p.c = c;
    for (std::size_t f = 0; f < folds.size(); ++f) {
      const RankingFit fit = FitRankingSvm(train_sets[f], c, options);
      p.fold_accuracy.push_back(Accuracy(test_sets[f], fit.weights));
      progress.Advance();
    }
    SummariseFolds(p.fold_accuracy, &p.mean_accuracy, &p.std_accuracy);
    points.push_back(std::move(p));
  }
  return points;
}

LegTrainingResult TrainLegWeights(const std::vector<LabelGroup>& all_groups, Leg leg,
                                  const RankingSvmOptions& options, std::string_view what) {
  ValidateOptions(options);
  const std::vector<LabelGroup> groups = GroupsOfLeg(all_groups, leg);
  const int n = static_cast<int>(groups.size());
  const int needed = std::max(options.min_groups, options.folds);
  if (n < needed) {
    std::ostringstream msg;
    msg << "label file '" << what << "' has " << n << " groups for leg " << LegName(leg)
        << "; training needs at least " << needed << " (at least " << options.min_groups
        << " and at least --folds " << options.folds << ")";
    throw InputError(msg.str());
  }
  const FeatureStandardisation s = FeatureStandardisation::Fit(groups);
  if (std::all_of(s.constant.begin(), s.constant.end(), [](bool b) { return b; })) {
    throw InputError("label file '" + std::string(what) + "': every feature is constant over the " +
                     std::to_string(n) + " groups of leg " + std::string(LegName(leg)) +
                     "; there is nothing to learn");
  }

  LegTrainingResult r;
  r.leg = leg;
  r.groups = n;
  ProgressCounter progress(
      options.progress, "training " + std::string(LegName(leg)),
      options.c_grid.size() * static_cast<std::size_t>(options.folds) + 1);  // + the final fit
  RankingSvmOptions cv_options = options;
  if (options.progress) cv_options.progress = progress.Nested();
  r.cv_grid = CrossValidateRankingSvm(groups, cv_options);
  // Best mean CV accuracy; on a tie the smallest C (grid order need not be sorted).
  const CrossValidationPoint* best = nullptr;
  for (const auto& p : r.cv_grid) {
    if (best == nullptr || p.mean_accuracy > best->mean_accuracy ||
        (p.mean_accuracy == best->mean_accuracy && p.c < best->c)) {
      best = &p;
    }
  }
  r.c = best->c;
  r.cv_accuracy = best->mean_accuracy;
  r.cv_std = best->std_accuracy;
  r.fit = FitRankingSvm(groups, r.c, options);
  progress.Advance();
  r.train = EvaluatePairwiseForLeg(groups, leg, r.fit.weights);
  return r;
}

nlohmann::json LegTrainingResultToJson(const LegTrainingResult& r) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& p : r.cv_grid) {
    grid.push_back({{"C", p.c}, {"cv_accuracy", p.mean_accuracy}, {"cv_std", p.std_accuracy}});
  }
  return {{"groups", r.groups},
          {"train_accuracy", r.train.accuracy().value_or(0.0)},
          {"train_pairs", r.train.pairs},
          {"train_correct", r.train.correct},
          {"cv_accuracy", r.cv_accuracy},
          {"cv_std", r.cv_std},
          {"C", r.c},
          {"cv_grid", std::move(grid)}};
}

}  // namespace foothold
