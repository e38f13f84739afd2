#pragma once
/// @file
/// Every header of foothold::recording: ROS 1 and ROS 2 recordings, their PointCloud2 and TF
/// messages and the transform tree (docs/ROS.md). Link foothold::recording
/// (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/io/recording/recording.h"         // IWYU pragma: export
#include "foothold/io/recording/recording_clouds.h"  // IWYU pragma: export
#include "foothold/io/recording/ros_messages.h"      // IWYU pragma: export
#include "foothold/io/recording/tf_buffer.h"         // IWYU pragma: export
