#include "foothold/io/recording/recording_clouds.h"

#include <charconv>

#include "foothold/base/error.h"
#include "foothold/io/recording/ros_messages.h"

namespace foothold {
namespace {

std::optional<std::size_t> ParseIndex(std::string_view text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string Where(const Recording& r, const std::string& topic, std::size_t index) {
  return "recording '" + r.path + "', topic '" + topic + "', message " + std::to_string(index);
}

// The messages of the TF topics in one buffer.
TfBuffer ReadTf(const Recording& r) {
  TfBuffer tf;
  for (const RecordedMessage& m : r.messages) {
    const RecordingTopic& t = r.topics[m.topic];
    if (!IsTfTopic(t.name) || !IsTfMessageType(t.types[m.type])) continue;
    const std::string where = Where(r, t.name, m.index);
    for (const StampedTransform& s : DecodeTfMessage(m.data, t.encoding, where)) {
      tf.Add(s, IsStaticTfTopic(t.name), where);
    }
  }
  return tf;
}

// The topic's indices [first, last] the selection names; UsageError beyond the topic.
std::pair<std::size_t, std::size_t> Resolve(const MessageSelection& s, const RecordingTopic& t,
                                            const Recording& r) {
  if (t.messages == 0) {
    throw InputError("recording '" + r.path + "', topic '" + t.name + "' holds no message");
  }
  if (s.last_only) return {t.messages - 1, t.messages - 1};
  const std::size_t last = s.last.value_or(t.messages - 1);
  if (last >= t.messages) {
    throw UsageError("--messages " + s.text + ": topic '" + t.name + "' of recording '" + r.path +
                     "' has " + std::to_string(t.messages) + " messages, 0 to " +
                     std::to_string(t.messages - 1));
  }
  return {s.first, last};
}

// The pose of the cloud `c` (message `index`) in `frame`: true, or false with the reason of a
// lookup out of TF's time range; InputError when TF never connects the frames.
bool Place(const TfBuffer& tf, const std::string& frame, RecordingFrame& c,
           const std::string& where, std::string* problem) {
  if (c.frame_id == frame) return true;
  const TfLookup found = tf.Lookup(frame, c.frame_id, c.stamp_ns);
  if (found.ok()) {
    c.target_from_cloud = found.target_from_source;
    return true;
  }
  *problem = "cannot transform its frame '" + c.frame_id + "' into the frame '" + frame +
             "': " + found.problem;
  if (found.status != TfLookup::Status::kOutOfRange) throw InputError(where + ": " + *problem);
  return false;
}

}  // namespace

MessageSelection ParseMessageSelection(std::string_view text) {
  MessageSelection s;
  s.text = std::string(text);
  if (text == "all") return s;
  if (text == "first") {
    s.last = 0;
    return s;
  }
  if (text == "last") {
    s.last_only = true;
    return s;
  }
  const std::size_t colon = text.find(':');
  const auto a = ParseIndex(text.substr(0, colon));
  const auto b = colon == std::string_view::npos ? a : ParseIndex(text.substr(colon + 1));
  const bool open_end = colon != std::string_view::npos && colon + 1 == text.size();
  if (!a || (!b && !open_end) || (b && *b < *a)) {
    throw UsageError("--messages: '" + s.text +
                     "' is none of all, first, last, N, A:B (A <= B, inclusive) or A: (indices "
                     "from 0)");
  }
  s.first = *a;
  if (!open_end) s.last = b;
  return s;
}

bool IsTfTopic(std::string_view topic) {
  return topic == "/tf" || topic == "tf" || IsStaticTfTopic(topic);
}
bool IsStaticTfTopic(std::string_view topic) {
  return topic == "/tf_static" || topic == "tf_static";
}
bool IsPointCloud2Type(std::string_view type) {
  return type == "sensor_msgs/PointCloud2" || type == "sensor_msgs/msg/PointCloud2";
}
bool IsTfMessageType(std::string_view type) {
  return type == "tf2_msgs/TFMessage" || type == "tf/tfMessage" || type == "tf2_msgs/msg/TFMessage";
}

std::size_t RecordingClouds::points_total() const {
  std::size_t n = 0;
  for (const RecordingFrame& f : frames) n += f.points_total;
  return n;
}
std::size_t RecordingClouds::nonfinite() const {
  std::size_t n = 0;
  for (const RecordingFrame& f : frames) n += f.nonfinite;
  return n;
}
std::vector<Eigen::Vector3d> RecordingClouds::PointsInFrame() const {
  std::vector<Eigen::Vector3d> out;
  for (const RecordingFrame& f : frames) {
    for (const Eigen::Vector3d& p : f.points_C) out.push_back(f.target_from_cloud * p);
  }
  return out;
}

RecordingClouds CloudsFromRecording(const Recording& r, const RecordingCloudOptions& options) {
  const RecordingTopic* topic = r.FindTopic(options.topic);
  if (topic == nullptr) {
    throw InputError("recording '" + r.path + "' has no topic '" + options.topic +
                     "'; its topics: " + r.TopicList());
  }
  for (const std::string& type : topic->types) {
    if (!IsPointCloud2Type(type)) {
      throw InputError("recording '" + r.path + "', topic '" + topic->name + "' carries " + type +
                       ", not sensor_msgs/PointCloud2");
    }
  }
  const auto [first, last] = Resolve(options.messages, *topic, r);
  const TfBuffer tf = ReadTf(r);
  RecordingClouds out;
  out.topic_messages = topic->messages;
  out.tf_transforms = tf.transforms();
  out.frame = NormalizeFrameId(options.frame);
  const std::size_t topic_index = static_cast<std::size_t>(topic - r.topics.data());
  for (const RecordedMessage& m : r.messages) {
    if (m.topic != topic_index || m.index < first || m.index > last) continue;
    ++out.selected;
    const std::string where = Where(r, topic->name, m.index);
    CloudMessage cloud = DecodePointCloud2(m.data, topic->encoding, where);
    RecordingFrame f;
    f.index = m.index;
    f.stamp_ns = cloud.stamp_ns;
    f.frame_id = NormalizeFrameId(cloud.frame_id);
    f.points_total = cloud.points_total();
    f.nonfinite = cloud.nonfinite;
    f.points_C = std::move(cloud.points);
    if (out.frame.empty()) out.frame = f.frame_id;
    std::string problem;
    if (Place(tf, out.frame, f, where, &problem)) {
      out.frames.push_back(std::move(f));
    } else if (out.skipped_no_transform++ == 0) {
      out.first_skipped = m.index;
      out.first_skip_problem = problem;
    }
  }
  const std::string what = "recording '" + r.path + "', topic '" + topic->name + "'";
  if (out.frames.empty()) {
    throw InputError(what + ": none of the " + std::to_string(out.selected) +
                     " messages selected could be placed; message " +
                     std::to_string(out.first_skipped) + ": " + out.first_skip_problem);
  }
  if (out.points_total() == out.nonfinite()) {
    throw InputError(what + ": the " + std::to_string(out.frames.size()) +
                     " messages placed hold no finite point (" + std::to_string(out.nonfinite()) +
                     " non-finite)");
  }
  return out;
}

RecordingClouds ReadRecordingClouds(const std::string& path, const RecordingCloudOptions& options) {
  RecordingReadOptions read;
  read.keep_topics = {options.topic, "/tf", "tf", "/tf_static", "tf_static"};
  return CloudsFromRecording(ReadRecording(path, read), options);
}

}  // namespace foothold
