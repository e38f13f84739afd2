#pragma once
/// @file
/// The JSON API of `foothold label` (docs/LABEL.md) without sockets: one function answers one
/// request on a LabelSession. LabelServer's routes call it; tests and fuzzers can call it
/// directly. Bad requests are answered (400, 404, 405, 413 with {"error": "..."}), never thrown.

#include <climits>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "foothold/learning/label/group_view.h"
#include "foothold/learning/label/label_session.h"

namespace foothold {

/// Largest request body the API reads [bytes], whatever its transfer encoding: an order is a few
/// dozen bytes ({"group_id":12,"order":[2,0,3,1]}); 64 KiB bounds what one request can make
/// the server hold.
inline constexpr std::size_t kMaxLabelRequestBytes = 64 * 1024;

/// Largest "group_id" the API accepts: a sequence index is an int (0 to INT_MAX).
inline constexpr long long kMaxLabelGroupId = INT_MAX;

/// One answer of the API: an HTTP status and its JSON body.
struct LabelApiResponse {
  int status{200};   ///< HTTP status code.
  std::string body;  ///< Compact JSON text; {"error": "one sentence"} when status >= 400.
};

/// The JSON state of GET /api/group: {"status":{...},"group":{...}|null} (docs/LABEL.md).
nlohmann::ordered_json SessionStateToJson(LabelSession& session, const GroupViewOptions& view);

/// The answer {"error": message} with `status` (invalid UTF-8 in `message` replaced).
LabelApiResponse LabelApiError(const std::string& message, int status);

/// The 413 answer to a request of `method` `path` whose body is longer than
/// kMaxLabelRequestBytes.
LabelApiResponse BodyTooLargeResponse(std::string_view method, std::string_view path);

/// Answers `method` `path` with request `body` on `session` (docs/LABEL.md):
///  - GET (or HEAD) /api/group: 200 and the state;
///  - POST /api/order {"group_id": int, "order": [4 ints]}: 200, the state and "saved_label";
///  - POST /api/skip {"group_id": int}, POST /api/finish: 200 and the state;
///  - POST /api/train {"model": "linear"|"boosted"} (model optional, default linear): 200, the
///    state and "trained" (TrainFromSession, label_training.h); 400 when training is off or
///    fails (too few groups of a leg), with nothing written.
/// Errors, each with one sentence naming the route and the offending field and value (quoted
/// briefly, QuoteForMessage): 413 for a body longer than kMaxLabelRequestBytes; 400 for a body
/// that is not a JSON object (ParseJson: nested deeper than kMaxJsonDepth included), a missing
/// field, a "group_id" that is not an integer from 0 to kMaxLabelGroupId, an "order" that is not 4
/// integers from 0 to 3, a stale group or an ended session (LabelSession's InputError); 404 for
/// another path; 405 for another method on an API path; 500 for an internal error (a bug).
/// Not thread-safe: callers serialise the calls on one session.
LabelApiResponse HandleLabelRequest(LabelSession& session, const GroupViewOptions& view,
                                    std::string_view method, std::string_view path,
                                    std::string_view body);

}  // namespace foothold
