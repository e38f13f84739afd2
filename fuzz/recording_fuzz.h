#pragma once
// What the recording fuzz targets do with a recording that reads: decode every PointCloud2 and TF
// message it keeps (rejections are InputError), put the transforms in a TF tree and look every
// cloud's frame up in the first frame TF names, at the cloud's stamp. A lookup that succeeds must
// give a finite rigid transform.
#include <cmath>
#include <cstdlib>

#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"
#include "foothold/io/recording/recording_clouds.h"
#include "foothold/io/recording/ros_messages.h"
#include "foothold/io/recording/tf_buffer.h"

namespace foothold::fuzz {

inline void DecodeEverything(const Recording& r) {
  TfBuffer tf;
  std::vector<CloudMessage> clouds;
  for (const RecordedMessage& m : r.messages) {
    const RecordingTopic& t = r.topics[m.topic];
    try {
      if (IsTfMessageType(t.types[m.type])) {
        for (const StampedTransform& s : DecodeTfMessage(m.data, t.encoding, "tf")) {
          tf.Add(s, IsStaticTfTopic(t.name), "tf");
        }
      } else {
        CloudMessage c = DecodePointCloud2(m.data, t.encoding, "cloud");
        if (c.points_total() != c.points.size() + c.nonfinite) std::abort();
        for (const auto& p : c.points) {
          if (!p.allFinite()) std::abort();
        }
        clouds.push_back(std::move(c));
      }
    } catch (const InputError&) {
    }
  }
  const std::vector<std::string> frames = tf.Frames();
  if (frames.empty()) return;
  for (const CloudMessage& c : clouds) {
    const TfLookup found = tf.Lookup(frames.front(), c.frame_id, c.stamp_ns);
    if (found.ok() && !found.target_from_source.matrix().allFinite()) std::abort();
  }
}

}  // namespace foothold::fuzz
