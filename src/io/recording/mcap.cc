// The MCAP reader (rosbag2's default storage, docs/ROS.md): the data section's records from the
// header to DataEnd, chunks (none, lz4, zstd; their CRC checked when given), then the summary
// section up to the footer and the closing magic; the Statistics record, when present, must agree
// with the messages, channels and chunks read.
#include <zlib.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>

#include "byte_cursor.h"
#include "decompress.h"
#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"
#include "recording_builder.h"

namespace foothold {
namespace {

using internal::ByteCursor;

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0B,
  kDataEnd = 0x0F
};

std::string String(ByteCursor& c, std::string_view what) {
  return std::string(c.Bytes(c.U32(what), what));
}

struct Channel {
  std::size_t id;  // the builder's
  std::uint16_t schema;
  std::string topic, encoding;
};

// What a Statistics record declares.
struct Statistics {
  std::uint64_t messages{0}, channels{0}, chunks{0};
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

class McapReader {
 public:
  McapReader(std::string_view bytes, const std::string& name, const RecordingReadOptions& options)
      : bytes_(bytes),
        where_("MCAP file '" + name + "'"),
        builder_(name, RecordingFormat::kMcap, "MCAP", options) {}

  Recording Read() {
    if (bytes_.substr(0, kMagic.size()) != kMagic) {
      throw InputError(where_ + " does not start with the MCAP magic");
    }
    if (bytes_.size() < 2 * kMagic.size() ||
        bytes_.substr(bytes_.size() - kMagic.size()) != kMagic) {
      throw InputError(where_ + " does not end with the MCAP magic: the file is truncated");
    }
    ByteCursor c(bytes_.substr(0, bytes_.size() - kMagic.size()), where_);
    c.Bytes(kMagic.size(), "the magic");
    bool footer = false;
    while (!c.at_end()) {
      if (footer) c.Fail("has records after its footer, at byte " + std::to_string(c.position()));
      footer = ReadRecord(c, false);
    }
    if (!footer) throw InputError(where_ + " has no footer record: the file is truncated");
    CheckStatistics();
    builder_.recording().chunks = chunks_;
    return builder_.Finish();
  }

 private:
  // One record of the file (in_chunk false) or of a chunk; true for the footer.
  bool ReadRecord(ByteCursor& c, bool in_chunk) {
    const std::size_t at = c.position();
    const std::uint8_t op = c.U8("a record's opcode");
    const std::uint64_t length = c.U64("a record's length");
    if (length > c.remaining()) {
      c.Fail("record at byte " + std::to_string(at) + " (opcode " + std::to_string(op) +
             ") declares " + std::to_string(length) + " bytes, but only " +
             std::to_string(c.remaining()) + " follow (cut short, or a length that lies)");
    }
    const std::string where = c.where() + ", record at byte " + std::to_string(at);
    ByteCursor r(c.Bytes(length, "a record"), where);
    if (at == kMagic.size() && !in_chunk && op != kHeader) r.Fail("is not the header record");
    if (in_chunk && op != kSchema && op != kChannel && op != kMessage) {
      r.Fail("has opcode " + std::to_string(op) + " inside a chunk (schemas, channels, messages)");
    }
    switch (op) {
      case kSchema: ReadSchema(r); break;
      case kChannel: ReadChannel(r); break;
      case kMessage: ReadMessage(r); break;
      case kChunk: ReadChunk(r); break;
      case kStatistics: ReadStatistics(r); break;
      case kFooter: return true;
      default: break;  // header, indexes, attachments, metadata, summary offsets, data end
    }
    return false;
  }

  void ReadSchema(ByteCursor& r) {
    const std::uint16_t id = r.U16("the schema id");
    std::string name = String(r, "the schema name");
    String(r, "the schema encoding");
    r.Bytes(r.U32("the schema data"), "the schema data");
    if (id == 0) r.Fail("declares schema id 0, which means no schema");
    const auto [it, added] = schemas_.emplace(id, name);
    if (!added && it->second != name) {
      r.Fail("declares schema " + std::to_string(id) + " as " + name + ", but it was " +
             it->second);
    }
  }

  void ReadChannel(ByteCursor& r) {
    const std::uint16_t id = r.U16("the channel id");
    const std::uint16_t schema = r.U16("the channel's schema id");
    std::string topic = String(r, "the topic");
    std::string encoding = String(r, "the message encoding");
    r.Bytes(r.U32("the channel metadata"), "the channel metadata");
    const auto s = schemas_.find(schema);
    if (schema != 0 && s == schemas_.end()) {
      r.Fail("declares channel " + std::to_string(id) + " with schema " + std::to_string(schema) +
             ", never declared before it");
    }
    const std::string type = schema == 0 ? "" : s->second;
    const MessageEncoding enc = encoding == "ros1" ? MessageEncoding::kRos1 : MessageEncoding::kCdr;
    const auto it = channels_.find(id);
    if (it != channels_.end()) {
      if (it->second.topic != topic || it->second.schema != schema) {
        r.Fail("declares channel " + std::to_string(id) + " as " + topic + ", but it was " +
               it->second.topic);
      }
      return;
    }
    channels_.emplace(id, Channel{builder_.Declare(topic, type, enc), schema, topic, encoding});
  }

  void ReadMessage(ByteCursor& r) {
    const std::uint16_t channel = r.U16("the channel id");
    r.U32("the sequence");
    const std::uint64_t log_time = r.U64("the log time");
    r.U64("the publish time");
    const auto it = channels_.find(channel);
    if (it == channels_.end()) {
      r.Fail("is a message of channel " + std::to_string(channel) + ", never declared before it");
    }
    ++channel_counts_[channel];
    ++messages_;
    builder_.Add(it->second.id, static_cast<std::int64_t>(log_time), r.Rest(), r.where());
  }

  void ReadChunk(ByteCursor& r) {
    r.U64("the start time");
    r.U64("the end time");
    const std::uint64_t size = r.U64("the uncompressed size");
    const std::uint32_t crc = r.U32("the uncompressed CRC");
    const std::string method = String(r, "the compression");
    const std::string_view records = r.Bytes(r.U64("the records' length"), "the records");
    if (!r.at_end()) r.Fail("has bytes after its records");
    internal::Compression compression = internal::Compression::kNone;
    if (method == "lz4") {
      compression = internal::Compression::kLz4Frame;
    } else if (method == "zstd") {
      compression = internal::Compression::kZstd;
    } else if (!method.empty()) {
      r.Fail("is a chunk compressed with '" + method + "' (read: none, lz4, zstd)");
    }
    const std::string where = r.where() + " (a chunk)";
    const std::string data = internal::Decompress(records, compression, size, where);
    if (crc != 0) {
      const auto* p = reinterpret_cast<const Bytef*>(data.data());
      uLong sum = crc32(0L, Z_NULL, 0);
      for (std::size_t done = 0; done < data.size();) {  // zlib takes 32-bit lengths
        const uInt n = static_cast<uInt>(std::min<std::size_t>(data.size() - done, 1u << 30));
        sum = crc32(sum, p + done, n);
        done += n;
      }
      if (sum != crc) r.Fail("is a chunk whose CRC does not match its uncompressed records");
    }
    ++chunks_;
    ByteCursor c(data, where);
    while (!c.at_end()) ReadRecord(c, true);
  }

  void ReadStatistics(ByteCursor& r) {
    stats_.emplace();
    stats_->messages = r.U64("the message count");
    r.U16("the schema count");
    stats_->channels = r.U32("the channel count");
    r.U32("the attachment count");
    r.U32("the metadata count");
    stats_->chunks = r.U32("the chunk count");
    r.U64("the start time");
    r.U64("the end time");
    ByteCursor m(r.Bytes(r.U32("the channel message counts"), "the channel message counts"),
                 r.where());
    while (!m.at_end()) {
      const std::uint16_t channel = m.U16("a channel id");
      stats_->per_channel[channel] = m.U64("a message count");
    }
    stats_where_ = r.where();
  }

  // The Statistics record against what was read.
  void CheckStatistics() const {
    if (!stats_) return;
    const auto mismatch = [&](const char* what, std::uint64_t declared, std::uint64_t found) {
      if (declared != found) {
        throw InputError(stats_where_ + " (statistics) declares " + std::to_string(declared) + " " +
                         what + ", the file holds " + std::to_string(found));
      }
    };
    mismatch("messages", stats_->messages, messages_);
    mismatch("channels", stats_->channels, channels_.size());
    mismatch("chunks", stats_->chunks, chunks_);
    for (const auto& [channel, n] : stats_->per_channel) {
      const auto it = channel_counts_.find(channel);
      mismatch("messages on a channel", n, it == channel_counts_.end() ? 0 : it->second);
    }
  }

  std::string_view bytes_;
  std::string where_;
  internal::RecordingBuilder builder_;
  std::map<std::uint16_t, std::string> schemas_;  // id -> name
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t messages_{0};
  std::size_t chunks_{0};
  std::optional<Statistics> stats_;
  std::string stats_where_;
};

}  // namespace

Recording ReadMcapFromBuffer(std::string_view bytes, const std::string& name,
                             const RecordingReadOptions& options) {
  return McapReader(bytes, name, options).Read();
}

}  // namespace foothold
