# Robot recordings (docs/ROS.md): ROS 1 bags and ROS 2 bags (MCAP, sqlite3), their PointCloud2
# and TF messages, the transform tree. A layer of its own (foothold::recording) above io, so that
# only a program that reads recordings links the decompressors and SQLite.
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(SQLite3 REQUIRED)
foothold_add_library(recording
  SOURCES recording.cc ros1_bag.cc mcap.cc rosbag2.cc ros_messages.cc tf_buffer.cc
          recording_clouds.cc byte_cursor.cc decompress.cc
  DEPS foothold::io Eigen3::Eigen
  PRIVATE_DEPS BZip2::BZip2 PkgConfig::LZ4 PkgConfig::ZSTD SQLite::SQLite3 yaml-cpp ZLIB::ZLIB)
foothold_add_test(recording_test SOURCES test/ros1_bag_test.cc test/ros2_bag_test.cc
  DEPS foothold::recording)
