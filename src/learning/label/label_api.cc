#include "foothold/learning/label/label_api.h"

#include <array>
#include <cstdint>
#include <exception>
#include <optional>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold/learning/label/label_training.h"

namespace foothold {
namespace {

using Json = nlohmann::json;

// The API's routes and the method each takes (docs/LABEL.md).
struct Route {
  std::string_view path;
  std::string_view method;
};
constexpr std::array<Route, 5> kRoutes{{{"/api/group", "GET"},
                                        {"/api/order", "POST"},
                                        {"/api/skip", "POST"},
                                        {"/api/finish", "POST"},
                                        {"/api/train", "POST"}}};

LabelApiResponse JsonResponse(const nlohmann::ordered_json& j, int status = 200) {
  return {status, j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace)};
}

// The request body as a JSON object ({} when empty); InputError otherwise.
Json ParseBody(std::string_view body, const std::string& route) {
  if (body.empty()) return Json::object();
  Json j = ParseJson(body, "the body of " + route, kMaxLabelRequestBytes);
  if (!j.is_object()) {
    throw InputError("the body of " + route + " must be a JSON object, got " + JsonForMessage(j));
  }
  return j;
}

// `value` when it is an integer from `min` to `max`; nothing otherwise (floats included).
std::optional<long long> IntegerIn(const Json& value, long long min, long long max) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(max)) return std::nullopt;
    return min <= static_cast<long long>(v) ? std::optional<long long>(v) : std::nullopt;
  }
  if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (v < min || v > max) return std::nullopt;
    return v;
  }
  return std::nullopt;
}

int GroupIdOf(const Json& body, const std::string& route) {
  const auto it = body.find("group_id");
  if (it == body.end()) {
    throw InputError(route + " needs \"group_id\": the integer id of the group on offer");
  }
  const std::optional<long long> id = IntegerIn(*it, 0, kMaxLabelGroupId);
  if (!id) {
    throw InputError(route + ": \"group_id\" must be an integer from 0 to " +
                     std::to_string(kMaxLabelGroupId) + ", got " + JsonForMessage(*it));
  }
  return static_cast<int>(*id);
}

std::vector<int> OrderOf(const Json& body, const std::string& route) {
  const auto it = body.find("order");
  if (it == body.end() || !it->is_array() || it->size() != static_cast<std::size_t>(kGroupSize)) {
    throw InputError(route +
                     " needs \"order\": the 4 candidate indices 0..3 from best to worst, got " +
                     (it == body.end() ? std::string("none") : JsonForMessage(*it)));
  }
  std::vector<int> order;
  for (const Json& v : *it) {
    const std::optional<long long> c = IntegerIn(v, 0, kGroupSize - 1);
    if (!c) {
      throw InputError(route + ": \"order\" entries must be candidate indices from 0 to 3, got " +
                       JsonForMessage(v));
    }
    order.push_back(static_cast<int>(*c));
  }
  return order;
}

LabelApiResponse Dispatch(LabelSession& session, const GroupViewOptions& view,
                          std::string_view path, std::string_view body, const std::string& route) {
  if (path == "/api/group") return JsonResponse(SessionStateToJson(session, view));
  if (path == "/api/order") {
    const Json j = ParseBody(body, route);
    const int group_id = GroupIdOf(j, route);
    const std::vector<int> order = OrderOf(j, route);
    const LabelGroup label = session.Submit(group_id, order);
    nlohmann::ordered_json state = SessionStateToJson(session, view);
    state["saved_label"] = LabelGroupToJson(label);
    return JsonResponse(state);
  }
  if (path == "/api/skip") {
    session.Skip(GroupIdOf(ParseBody(body, route), route));
    return JsonResponse(SessionStateToJson(session, view));
  }
  if (path == "/api/train") {
    const CostModel model = TrainRequestModel(ParseBody(body, route), route);
    nlohmann::ordered_json trained = TrainFromSession(session, model);
    nlohmann::ordered_json state = SessionStateToJson(session, view);
    state["trained"] = std::move(trained);
    return JsonResponse(state);
  }
  session.Finish();  // "/api/finish"; its body is not read
  return JsonResponse(SessionStateToJson(session, view));
}

}  // namespace

nlohmann::ordered_json SessionStateToJson(LabelSession& session, const GroupViewOptions& view) {
  const LabelSessionSummary& s = session.summary();
  const LabelSessionOptions& o = session.options();
  nlohmann::ordered_json status;
  status["saved"] = s.saved;
  status["target"] = o.target_groups ? nlohmann::ordered_json(*o.target_groups) : nullptr;
  status["existing"] = s.existing;
  status["existing_matched"] = s.existing_matched;
  status["skipped"] = s.skipped;
  status["done"] = session.done();
  status["stop_reason"] = LabelStopReasonName(s.stop_reason);
  status["source"] = session.source();
  status["map"] = o.map_path;
  status["labels"] = o.labels_path;
  status["seed"] = o.groups.seed;
  status["leg"] = o.leg ? std::string(LegName(*o.leg)) : std::string("all");
  status["pool"] = CandidatePoolName(o.groups.pool);
  status["cells_invalid_skipped"] = s.sampling.cells_invalid;
  status["weights_out"] = o.weights_path.empty() ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json(o.weights_path);
  nlohmann::ordered_json j;
  j["status"] = std::move(status);
  if (session.done()) {
    j["group"] = nullptr;
  } else {
    j["group"] = GroupViewToJson(session.model(), session.map(), session.current(),
                                 session.current_id(), o.groups.selection, view);
  }
  return j;
}

LabelApiResponse LabelApiError(const std::string& message, int status) {
  nlohmann::ordered_json j;
  j["error"] = message;
  return JsonResponse(j, status);
}

LabelApiResponse BodyTooLargeResponse(std::string_view method, std::string_view path) {
  return LabelApiError("the body of " + QuoteForMessage(method) + " " + QuoteForMessage(path) +
                           " is larger than the limit of " + std::to_string(kMaxLabelRequestBytes) +
                           " bytes",
                       413);
}

LabelApiResponse HandleLabelRequest(LabelSession& session, const GroupViewOptions& view,
                                    std::string_view method, std::string_view path,
                                    std::string_view body) {
  const Route* route = nullptr;
  for (const Route& r : kRoutes) {
    if (r.path == path) route = &r;
  }
  const std::string name = QuoteForMessage(method) + " " + QuoteForMessage(path);
  if (route == nullptr) {
    return LabelApiError(
        "unknown API path in " + name +
            " (the API is GET /api/group, POST /api/order, /api/skip, /api/finish, /api/train)",
        404);
  }
  const bool head = method == "HEAD" && route->method == "GET";
  if (method != route->method && !head) {
    return LabelApiError(
        name + ": " + std::string(route->path) + " takes " + std::string(route->method) + " only",
        405);
  }
  if (body.size() > kMaxLabelRequestBytes) return BodyTooLargeResponse(method, path);
  try {
    return Dispatch(session, view, path, body, name);
  } catch (const InputError& e) {
    return LabelApiError(e.what(), 400);
  } catch (const std::exception& e) {
    return LabelApiError(std::string("internal error: ") + e.what(), 500);
  }
}

}  // namespace foothold
