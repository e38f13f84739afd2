#pragma once
/// @file
/// The label page's training (docs/LABEL.md, "Training from the page"): POST /api/train learns a
/// cost of the model the request names from every group of the session's label file and writes
/// it to the weights file the server was started with (`foothold label --weights-out FILE`), the
/// same file `foothold train` would write from those labels with its defaults.

#include <nlohmann/json.hpp>
#include <string>

#include "foothold/learning/cost_learning.h"
#include "foothold/learning/label/label_session.h"

namespace foothold {

/// The model of a POST /api/train body: its "model" field, "linear" or "boosted" (kLinear when
/// absent). InputError naming `route` and quoting the value when it is another string or not a
/// string.
CostModel TrainRequestModel(const nlohmann::json& body, const std::string& route);

/// Trains `model` on every group of session.options().labels_path (the groups of other sessions
/// included) over their feature set, with the learner's default options (5 folds, seed 1), and
/// writes the weights atomically to session.options().weights_path. Returns {"model":m,
/// "weights":path,"feature_set":s,"groups":n,"legs":{"LF":{"groups":n,"train_accuracy":a,
/// "cv_accuracy":a,"cv_std":s},...}}. InputError when training is off (no weights_path), no
/// group is saved yet, a leg has too few groups (the learner's message) or the file cannot be
/// written; nothing is written then.
nlohmann::ordered_json TrainFromSession(const LabelSession& session, CostModel model);

}  // namespace foothold
