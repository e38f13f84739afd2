// libFuzzer target: the input as the content of a walk shard file, read by ParseWalkShard (the
// reader behind foothold walk-merge). A shard read is written back (WalkShardToJson) and read
// again, and must come back as the same text; merging it alone into its run must succeed or
// name the missing shards. Finds: a crash, an exception other than InputError, or a shard the
// writer changes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/simulation/walk_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  WalkShard shard;
  try {
    shard = ParseWalkShard(text, "fuzz input");
  } catch (const InputError&) {
    return 0;  // a bad file, told as such
  }
  const std::string written = WalkShardToJson(shard).dump(1);
  if (WalkShardToJson(ParseWalkShard(written, "written shard")).dump(1) != written) std::abort();
  try {
    const WalkShard whole = MergeWalkShards({{"fuzz input", shard}});
    if (!shard.shard.whole()) std::abort();  // one shard of several cannot be whole
    (void)ExperimentDocument(whole).dump(1);
  } catch (const InputError&) {
    if (shard.shard.whole()) std::abort();  // shard 0 of 1 is the whole run
  }
  return 0;
}
