#include "foothold/learning/label/label_training.h"

#include <optional>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold/learning/label_group.h"

namespace foothold {

CostModel TrainRequestModel(const nlohmann::json& body, const std::string& route) {
  const auto it = body.find("model");
  if (it == body.end()) return CostModel::kLinear;
  const std::string* name = it->get_ptr<const std::string*>();
  const std::optional<CostModel> model =
      name ? ParseEnum(kCostModelNames, *name) : std::optional<CostModel>();
  if (!model) {
    throw InputError(route + ": \"model\" must be " + JoinEnumNames(kCostModelNames) + ", got " +
                     JsonForMessage(*it));
  }
  return *model;
}

nlohmann::ordered_json TrainFromSession(const LabelSession& session, CostModel model) {
  const LabelSessionOptions& o = session.options();
  if (o.weights_path.empty()) {
    throw InputError("training is off: start foothold label with --weights-out FILE");
  }
  if (session.summary().existing + session.summary().saved == 0) {
    throw InputError("label file '" + o.labels_path + "' holds no groups yet; nothing to train");
  }
  const std::vector<LabelGroup> labels = ReadLabelGroups(o.labels_path);
  const FeatureSet& set = CommonFeatureSet(labels);
  CostLearningOptions options;
  options.model = model;
  const LearnedCostModel learned = LearnCostModel(labels, set, options, o.labels_path);
  CostWeights weights = learned.weights;
  weights.source = "train:" + o.labels_path;
  weights.units = set.needs_leg_features()
                      ? std::string(kRawFeatureUnits) + "; " + std::string(kLegFeatureUnits)
                      : std::string(kRawFeatureUnits);
  nlohmann::ordered_json legs = nlohmann::ordered_json::object();
  nlohmann::ordered_json report_legs = nlohmann::ordered_json::object();
  for (const LegCostResult& r : learned.legs) {
    const std::string leg(LegName(r.leg));
    legs[leg] = {{"groups", r.groups},
                 {"train_accuracy", r.train.accuracy().value_or(0.0)},
                 {"cv_accuracy", r.cv_accuracy},
                 {"cv_std", r.cv_std}};
    report_legs[leg] = LegCostResultToJson(r);
  }
  nlohmann::ordered_json training = {{"labels", o.labels_path},
                                     {"feature_set", std::string(set.name())},
                                     {"model", std::string(CostModelName(model))},
                                     {"legs", report_legs}};
  weights.training = nlohmann::json::parse(training.dump());
  SaveWeights(o.weights_path, weights);
  return {{"model", std::string(CostModelName(model))},
          {"weights", o.weights_path},
          {"feature_set", std::string(set.name())},
          {"groups", static_cast<int>(labels.size())},
          {"legs", legs}};
}

}  // namespace foothold
