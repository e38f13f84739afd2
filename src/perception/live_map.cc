#include "foothold/perception/live_map.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "foothold/base/geometry.h"

namespace foothold {
void LiveMapOptions::Validate() const {
  if (!X_B_C.matrix().allFinite()) throw UsageError("live map option X_B_C is not finite");
  if (!(grid.resolution_m > 0.0) || grid.cols < 1 || grid.rows < 1 || !grid.origin.allFinite()) {
    throw UsageError(
        "live map option grid needs a positive resolution, at least one column and "
        "row and a finite origin");
  }
  if (!(std::isfinite(gravity_sigma_deg) && gravity_sigma_deg > 0.0)) {
    throw UsageError("live map option gravity_sigma_deg must be finite and > 0");
  }
  if (max_kept_frames < 1) throw UsageError("live map option max_kept_frames must be at least 1");
  registration.Validate();
  filter.Validate();
}

LiveMap::LiveMap(const LiveMapOptions& options) : options_(options), target_(options.registration) {
  options_.Validate();
}

void LiveMap::RequireTime(double time_s, const char* call) {
  if (!std::isfinite(time_s)) {
    throw LiveMapError(std::string("live map ") + call + ": the time is not finite");
  }
  if (has_pose() && time_s < last_time_s_) {
    std::ostringstream s;
    s << "live map " << call << ": time goes backwards (" << time_s << " s after " << last_time_s_
      << " s)";
    throw LiveMapError(s.str());
  }
  last_time_s_ = time_s;
}

void LiveMap::AddOdometry(double time_s, const Eigen::Isometry3d& X_Bold_Bnew,
                          const PoseCovariance& covariance) {
  if (!has_pose()) {
    throw LiveMapError(
        "live map AddOdometry: no frame yet (the first frame defines the map frame)");
  }
  RequireTime(time_s, "AddOdometry");
  try {
    filter_->Predict(X_Bold_Bnew, covariance);
  } catch (const InputError& e) {
    throw LiveMapError(std::string("live map AddOdometry: ") + e.what());
  }
}

LiveFrameReport LiveMap::AddFrame(const LiveFrame& frame) {
  RequireTime(frame.time_s, "AddFrame");
  if (frame.X_M_B_guess.has_value() != frame.guess_covariance.has_value()) {
    throw LiveMapError("live map AddFrame: a pose guess needs its covariance, and the reverse");
  }
  if (has_pose() && frame.camera != camera_) {
    throw LiveMapError("live map AddFrame: frame " + std::to_string(frames_) + " is of camera '" +
                       frame.camera + "', the map's frames of '" + camera_ + "'");
  }
  LiveFrameReport report;
  report.index = frames_;
  // 1. The first frame defines M; a later guess and the gravity are fused.
  try {
    if (!has_pose()) {
      camera_ = frame.camera;
      filter_.emplace(frame.X_M_B_guess.value_or(Eigen::Isometry3d::Identity()),
                      PoseCovariance::Zero(), options_.filter);
      map_.emplace(ElevationMap(options_.grid, filter_->pose().translation().z()),
                   options_.features, 1);
    } else if (frame.X_M_B_guess) {
      filter_->UpdateWithPose(*frame.X_M_B_guess, *frame.guess_covariance);
    }
    // 2. The registration, from the second frame.
    if (frames_ > 0 && options_.register_frames) Register(frame, &report);
    if (frame.gravity_up_B) {
      filter_->UpdateWithGravity(*frame.gravity_up_B, DegToRad(options_.gravity_sigma_deg));
    }
  } catch (const InputError& e) {
    throw LiveMapError(std::string("live map AddFrame: frame ") + std::to_string(frames_) + ": " +
                       e.what());
  }
  // 3. The points at the belief.
  const Eigen::Isometry3d X_M_C = filter_->pose() * options_.X_B_C;
  std::vector<Eigen::Vector3d> points_M;
  points_M.reserve(frame.points_C.size());
  for (const Eigen::Vector3d& p_C : frame.points_C) points_M.push_back(X_M_C * p_C);
  if (options_.register_frames) target_.Add(points_M);
  report.points = map_->AddPoints(points_M);
  map_->UpdateFeatures();
  KeepFrame(std::move(points_M));
  ++frames_;
  report.X_M_B = filter_->pose();
  report.covariance = filter_->covariance();
  return report;
}

void LiveMap::Register(const LiveFrame& frame, LiveFrameReport* report) {
  report->registered = true;
  report->registration = RegisterFrame(target_, frame.points_C, filter_->pose() * options_.X_B_C,
                                       options_.registration);
  if (!report->registration.accepted) {
    ++rejected_;
    report->fusion.reason = "the registration was rejected: " + report->registration.reason;
    return;
  }
  report->fusion =
      filter_->UpdateWithRegistration(report->registration, options_.X_B_C, options_.registration);
  if (!report->fusion.accepted) ++gated_;
}

void LiveMap::KeepFrame(std::vector<Eigen::Vector3d> points_M) {
  if (kept_.size() >= options_.max_kept_frames) {
    kept_.erase(kept_.begin());
    filter_->ForgetClonesBefore(kept_.front().clone);
    ++dropped_;
  }
  kept_.push_back({std::move(points_M), filter_->Clone()});
}

const Eigen::Isometry3d& LiveMap::pose() const {
  if (!has_pose()) throw LiveMapError("live map pose: no frame yet");
  return filter_->pose();
}

PoseCovariance LiveMap::covariance() const {
  if (!has_pose()) throw LiveMapError("live map covariance: no frame yet");
  return filter_->covariance();
}

const PoseFilter& LiveMap::filter() const {
  if (!has_pose()) throw LiveMapError("live map filter: no frame yet");
  return *filter_;
}

const IncrementalMap& LiveMap::map() const {
  if (!has_pose()) throw LiveMapError("live map map: no frame yet");
  return *map_;
}

Eigen::Matrix2d LiveMap::RelativeHorizontalCovariance(std::size_t kept_index,
                                                      const Eigen::Vector3d& p_M) const {
  if (kept_index >= kept_.size()) {
    throw LiveMapError("live map RelativeSigma: no kept frame " + std::to_string(kept_index));
  }
  const Eigen::Matrix3d C = filter_->RelativePositionCovariance(kept_[kept_index].clone, p_M);
  Eigen::Matrix2d out = C.topLeftCorner<2, 2>();
  out(0, 1) = out(1, 0) = 0.5 * (C(0, 1) + C(1, 0));
  return out;
}

double LiveMap::RelativeSigma(std::size_t kept_index, const Eigen::Vector3d& p_M) const {
  return std::sqrt(std::max(0.0, RelativeHorizontalCovariance(kept_index, p_M).trace()));
}

ElevationMap LiveMap::MapSeenFrom(const Eigen::Isometry3d& X_F_M, const GridGeometry& grid,
                                  std::vector<int>* last_frame) const {
  if (!has_pose()) throw LiveMapError("live map MapSeenFrom: no frame yet");
  ElevationMap out(grid, 0.0);
  if (last_frame) last_frame->assign(grid.cell_count(), -1);
  for (std::size_t k = 0; k < kept_.size(); ++k) {
    for (const Eigen::Vector3d& p_M : kept_[k].points_M) {
      const Eigen::Vector3d p_F = X_F_M * p_M;
      if (!out.AddPoint(p_F) || !last_frame) continue;
      (*last_frame)[grid.Linear(*grid.CellAt(p_F.head<2>()))] = static_cast<int>(k);
    }
  }
  return out;
}

}  // namespace foothold
