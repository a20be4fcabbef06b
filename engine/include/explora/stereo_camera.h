// The stereo camera that observes 3D point landmarks (reference 1.4).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "explora/appearance.h"
#include "explora/geometry.h"
#include "explora/rng.h"
#include "explora/validator.h"

namespace explora {

class World;
struct Landmark;

struct CameraConfig {
  double focal_px = 300;      // px, focal length; typically 300
  double baseline = 0.1;      // m, stereo baseline; typically 0.1
  int width_px = 320;         // px, image width; typically 320 (principal point at the centre)
  int height_px = 240;        // px, image height; typically 240
  double range_min = 0.0;     // m, shortest horizontal distance seen; typically 0
  double range_max = 5.0;     // m, longest horizontal distance seen; typically 5
  double sigma_c = 3.3;       // px, column noise; typically 3.3
  double sigma_r = 3.3;       // px, row noise; typically 3.3
  double sigma_d = 1.0;       // px, disparity noise; typically 1
  double truncate_sigmas = 3; // noise draws truncated at this many std-devs; typically 3
  double offset_x = -0.08;    // m, camera position in the robot frame; typically -0.08
  double offset_y = 0.08;     // m; typically 0.08
  double offset_z = 1.0;      // m; typically 1.0
  double occlusion_margin = 0.05;  // m, wall hits this close to the landmark are ignored; typically 0.05

  template <class V> void visit(V& v) {
    v.field("focal_px", focal_px, "px", "focal length");
    v.field("baseline", baseline, "m", "stereo baseline");
    v.field("width_px", width_px, "px", "image width");
    v.field("height_px", height_px, "px", "image height");
    v.field("range_min", range_min, "m", "shortest horizontal distance seen");
    v.field("range_max", range_max, "m", "longest horizontal distance seen");
    v.field("sigma_c", sigma_c, "px", "column noise std-dev");
    v.field("sigma_r", sigma_r, "px", "row noise std-dev");
    v.field("sigma_d", sigma_d, "px", "disparity noise std-dev");
    v.field("truncate_sigmas", truncate_sigmas, "1", "noise truncation, in std-devs");
    v.field("offset_x", offset_x, "m", "camera x in the robot frame");
    v.field("offset_y", offset_y, "m", "camera y in the robot frame");
    v.field("offset_z", offset_z, "m", "camera height");
    v.field("occlusion_margin", occlusion_margin, "m", "wall hits this close to a landmark do not occlude it");
  }
  void validate(Validator& check) const;
};

/// One landmark seen by one robot: the noisy pixels (column, row, disparity), and the 3D point
/// they back-project to in the ROBOT frame (x forward, y left, z up, origin at the robot centre
/// on the floor) with its covariance from the back-projection Jacobian at those pixels.
struct StereoObservation {
  StereoObservation() = default;
  /// A point observation alone (no pixels, no descriptor), as hand-made data has it.
  StereoObservation(int id, const Eigen::Vector3d& point_in, const Eigen::Matrix3d& covariance_in)
      : landmark_id(id), point(point_in), covariance(covariance_in) {}

  int landmark_id = -1;  // true identity, for back ends that use known association and for metrics
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pixel = Eigen::Vector3d::Zero();  // px, (column, row, disparity) as measured
  Descriptor descriptor;  // the landmark's descriptor as seen (empty when the camera reports none)
};

/// The descriptors a camera reports: the true ones (by landmark index in the World) plus
/// Gaussian noise of `noise` per value drawn from `rng` (the robot's descriptor-noise stream).
struct StereoAppearance {
  const std::vector<Descriptor>* descriptors = nullptr;  // none: observations carry no descriptor
  double noise = 0.0;
  Rng* rng = nullptr;
};

/// Pixel measurement (column, row, disparity) of a point in the camera frame, and back.
Eigen::Vector3d stereo_project(const Eigen::Vector3d& camera_point, const CameraConfig& config);
Eigen::Vector3d stereo_back_project(const Eigen::Vector3d& crd, const CameraConfig& config);
/// Covariance of the back-projected point: J diag(sc^2, sr^2, sd^2) J^T at (c, r, d).
Eigen::Matrix3d stereo_covariance(const Eigen::Vector3d& crd, const CameraConfig& config);
/// d(point)/d(c, r, d) of the back-projection at (c, r, d).
Eigen::Matrix3d stereo_back_projection_jacobian(const Eigen::Vector3d& crd, const CameraConfig& config);
/// The covariance of the pixel noise the camera draws: diag(sc^2, sr^2, sd^2) times the variance
/// ratio of a normal truncated at truncate_sigmas (0.973 at 3 sigma).
Eigen::Matrix3d stereo_pixel_covariance(const CameraConfig& config);

/// Simulates what the camera of a robot at `robot_pose` sees: field of view, range, image bounds,
/// occlusion by walls, truncated pixel noise, and each landmark's descriptor when `appearance`
/// gives them. Observations come sorted by landmark id.
void simulate_stereo(const World& world, const Pose2& robot_pose, const CameraConfig& config, Rng& rng,
                     std::vector<StereoObservation>& out, const StereoAppearance& appearance = {});

/// How many landmarks the camera at `robot_pose` sees under simulate_stereo's visibility rules
/// (field of view, range, image bounds, occlusion), without noise. Used by the start placement.
int count_visible_landmarks(const World& world, const Pose2& robot_pose, const CameraConfig& config);

}  // namespace explora
