#include "foothold/io/frame_folder.h"

#include <filesystem>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/json_parse.h"
#include "foothold/io/png.h"
#include "foothold/io/point_cloud_io.h"

namespace foothold {

FrameFolder::FrameFolder(const std::string& dir) : dir_(dir) {
  const std::string path = (std::filesystem::path(dir) / "poses.json").string();
  poses_ = ReadFramePoses(path);
  what_ = "pose list '" + path + "'";
  paths_ = FrameFolderFiles(dir_, poses_, what_);
}

FrameFolder::FrameFolder(const std::string& dir, std::vector<FramePose> poses,
                         const std::string& what)
    : dir_(dir), what_(what) {
  // The checks of a list read from a file: every key's and the whole list's.
  poses_ = ParseFramePoses(FramePosesToJson(poses), what_);
  paths_ = FrameFolderFiles(dir_, poses_, what_);
}

FramePoints FrameFolder::Load(std::size_t k) {
  FOOTHOLD_CHECK(k < poses_.size(), "frame " << k << " of " << poses_.size());
  if (poses_[k].depth) return LoadDepth(k);
  CloudReadResult read = ReadPointCloud(paths_[k]);
  if (read.cloud.empty()) {
    throw InputError("frame '" + paths_[k] + "' holds no finite point (" +
                     std::to_string(read.points_read) + " read); an empty frame cannot be placed");
  }
  FramePoints out;
  out.points_C = std::move(read.cloud.points);
  out.points_read = read.points_read;
  out.dropped_nonfinite = read.dropped_nonfinite;
  return out;
}

FramePoints FrameFolder::LoadDepth(std::size_t k) {
  const std::string where = what_ + ": frame " + std::to_string(k) + ", key \"file\": '" +
                            QuoteForMessage(poses_[k].file) + "'";
  const GrayImage image = DecodeGrayPng(ReadWholeFile(paths_[k], "depth image"), where);
  const std::pair<int, int> size{image.width, image.height};
  if (k == 0) size_ = size;
  if (!size_) Load(0);  // frame 0's size, which every other image must have
  if (size != *size_) {
    throw InputError(where + ": is " + std::to_string(size.first) + " x " +
                     std::to_string(size.second) + " px, frame 0's image " +
                     std::to_string(size_->first) + " x " + std::to_string(size_->second) +
                     " px; the frames of one camera have one size");
  }
  DepthPoints depth = DepthImageToPoints(image, *poses_[k].depth, where);
  if (depth.points_C.empty()) {
    throw InputError(where + ": no pixel of the " + std::to_string(depth.pixels) +
                     " has a measurement (all are 0); an empty frame cannot be placed");
  }
  FramePoints out;
  out.points_C = std::move(depth.points_C);
  out.points_read = depth.pixels;
  out.no_measurement = depth.no_measurement;
  out.width = image.width;
  out.height = image.height;
  return out;
}

}  // namespace foothold
