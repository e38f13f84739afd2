# Point cloud files: PCD (ascii, binary, binary_compressed), PLY, XYZ/CSV text, with validation.
# The readers are self-contained (see docs/POINT_CLOUDS.md for why Open3D is not used for them);
# Open3D serves the tests as an independent reference reader. The PNG reader (png_reader.cc)
# decodes with libpng and checks chunk CRCs with zlib.
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
foothold_add_library(io
  SOURCES point_cloud.cc point_cloud_io.cc pcd_format.cc ply_format.cc text_format.cc lzf.cc
          parse_util.cc frame_poses.cc frame_folder.cc depth_image.cc png.cc png_reader.cc
  DEPS foothold::base Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PNG::PNG ZLIB::ZLIB)
foothold_add_test(io_test SOURCES test/point_cloud_io_test.cc DEPS foothold::io Open3D::Open3D)
foothold_add_test(frame_poses_test SOURCES test/frame_poses_test.cc test/depth_image_test.cc
  DEPS foothold::io)
add_subdirectory(recording)
