#pragma once
/// @file
/// Fusing a frame's registration with the prior of its initial pose (docs/LOCALISATION.md, "The
/// covariance of a frame"): in information form, in the directions the registration constrains,
/// on the manifold. Poses and covariances in the pose list's convention (PoseCovariance in
/// foothold/io/frame_poses.h): delta = [dt; dw] [m, rad], translation first, applied on the left
/// with the rotation about the camera centre, X = (Exp(dw) R, t + dt).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "foothold/io/frame_poses.h"
#include "foothold/perception/frame_registration.h"

namespace foothold {

/// A pose perturbation [dt; dw]: translation [m], then rotation vector [rad].
using PoseDelta = Eigen::Matrix<double, 6, 1>;

/// The perturbation that takes X0 to X: dt = t - t0, dw = Log(R R0^T) (|dw| <= pi).
PoseDelta PoseDeltaBetween(const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X);
/// X0 perturbed by `delta`: (Exp(dw) R0, t0 + dt).
Eigen::Isometry3d ApplyPoseDelta(const Eigen::Isometry3d& X0, const PoseDelta& delta);

/// The information of an accepted registration about the camera pose, restricted to the
/// directions it constrains, in the units of PoseCovariance ([dt; dw], m^-2, m^-1 rad^-1,
/// rad^-2): RegistrationResult::information_matrix (rotation first, in units of scale_deg and
/// scale_m) keeps its eigen-directions whose eigenvalue reaches min_information, the others
/// dropped, and is converted: with s = [dw / scale_rad; dt / scale_m] = A [dt; dw], the
/// information is A^T Lambda_s A. Zero for a rejected frame (it says nothing of the pose).
PoseCovariance RegistrationInformation(const RegistrationResult& registration,
                                       const RegistrationOptions& options);

/// The fusion of `registration` (RegisterFrame from X_initial) with the prior N(X_initial,
/// covariance_initial): delta = PoseDeltaBetween(X_initial, registration.X_W_C), I =
/// RegistrationInformation, P = (covariance_initial^-1 + I)^-1, and the pose
/// ApplyPoseDelta(X_initial, P I delta). In the directions the frame leaves free the prior stays
/// as it was; in those it constrains well the registration prevails. Writes P (symmetric) to
/// `covariance_out` when not null. A rejected registration leaves X_initial and its covariance.
/// Throws InputError when covariance_initial is not a covariance (RequireCovariance) and
/// UsageError for bad options.
Eigen::Isometry3d FusePoseWithPrior(const RegistrationResult& registration,
                                    const Eigen::Isometry3d& X_initial,
                                    const PoseCovariance& covariance_initial,
                                    const RegistrationOptions& options,
                                    PoseCovariance* covariance_out);

}  // namespace foothold
