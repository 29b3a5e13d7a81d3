// Simulates LiDAR frames: every beam is cast from the sensor pose at its own firing time
// along the trajectory (so the frame carries the real motion distortion), and the return
// model decides whether and where a point is measured.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "core/types.h"
#include "sim/lidar_model.h"
#include "sim/random.h"
#include "sim/scene.h"
#include "sim/trajectory.h"

namespace ealio::sim {

class LidarSimulator {
 public:
  // T_body_lidar: the LiDAR in the body (reference IMU) frame. Throws SimError on an
  // invalid model.
  LidarSimulator(const LidarModelParams& model, const Eigen::Isometry3d& T_body_lidar,
                 std::uint64_t seed);

  // Frame k: points in the LiDAR frame, times absolute (sequence time + time_offset).
  LidarScan Scan(const Scene& scene, const Trajectory& trajectory, std::int64_t frame,
                 double time_offset = 0.0);

  const LidarModelParams& model() const { return model_; }

 private:
  // True if a surface at `range` with the given reflectivity and incidence cosine returns.
  bool Detected(double range, double reflectivity, double cos_incidence);

  LidarModelParams model_;
  Eigen::Isometry3d T_body_lidar_;
  std::uint64_t seed_;
  Rng rng_;
  double cos_max_incidence_;
};

}  // namespace ealio::sim
