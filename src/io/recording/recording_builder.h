#pragma once
/// @file
/// The part of every recording reader that is the same (not part of the public API): topics in
/// order of first appearance, message counts, kept messages under kMaxKeptMessageBytes.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "foothold/io/recording/recording.h"

namespace foothold::internal {

class RecordingBuilder {
 public:
  RecordingBuilder(const std::string& path, RecordingFormat format, std::string format_name,
                   const RecordingReadOptions& options);

  /// The (topic, type) pair a connection or channel stands for; the same pair gives the same id.
  std::size_t Declare(const std::string& topic, const std::string& type, MessageEncoding encoding);
  /// Counts a message of the pair `id` and keeps its bytes when its topic is kept; `where` names
  /// it in the message of InputError when the kept bytes pass kMaxKeptMessageBytes.
  void Add(std::size_t id, std::int64_t log_time_ns, std::string_view data,
           const std::string& where);
  /// Messages counted so far on pair `id`.
  std::size_t Count(std::size_t id) const { return counts_.at(id); }
  std::size_t declared() const { return pairs_.size(); }

  Recording& recording() { return recording_; }
  Recording Finish() { return std::move(recording_); }

 private:
  const RecordingReadOptions& options_;
  Recording recording_;
  std::map<std::pair<std::string, std::string>, std::size_t> ids_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;  // id -> (topic, type) indices
  std::vector<std::size_t> counts_;                         // id -> messages
  std::vector<bool> kept_;                                  // topic -> kept
  std::uint64_t kept_bytes_{0};
};

}  // namespace foothold::internal
