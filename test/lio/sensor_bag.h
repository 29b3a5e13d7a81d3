// Small bags of a sensor setup for the configuration-inference tests: LiDAR and IMU topics at
// chosen rates, units and frame ids, with or without transforms. A still platform, so the
// IMU measures gravity alone.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "io/bag_reader.h"
#include "io/bag_writer.h"

namespace ealio::lio::testing {

constexpr double kBagStart = 1600000000.0;

struct ImuStream {
  std::string topic;
  double rate = 200.0;  // Hz
  bool in_g = false;    // linear_acceleration in g (else m/s^2)
  std::string frame_id = "imu";
  double gravity = io::kStandardGravity;  // |a| as measured, m/s^2
};

struct LidarStream {
  std::string topic = "/livox/lidar";
  bool livox = true;  // CustomMsg (else PointCloud2, Velodyne layout)
  std::string frame_id = "lidar";
  bool all_around = false;  // points behind the sensor too (a 360-degree field of view)
};

struct SensorBag {
  std::vector<LidarStream> lidars = {LidarStream()};
  std::vector<ImuStream> imus;
  std::vector<io::FrameTransform> tf_static;
  double seconds = 1.5;
};

inline LidarScan RingScan(double t0, bool all_around) {
  LidarScan scan;
  scan.time_begin = t0;
  scan.time_end = t0 + 0.099;
  for (int i = 0; i < 100; ++i) {
    // Ahead of the sensor within +-35 degrees (an Avia), or all around it.
    const double az = all_around ? 2.0 * M_PI * i / 100.0 : (i / 99.0 - 0.5) * 1.2;
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(static_cast<float>(10.0 * std::cos(az)),
                                static_cast<float>(10.0 * std::sin(az)), 0.5f);
    p.time = t0 + 0.099 * i / 99.0;
    p.line = static_cast<std::uint8_t>(i % 4);
    scan.points.push_back(p);
  }
  return scan;
}

inline void WriteSensorBag(const std::string& path, const SensorBag& spec) {
  io::BagWriter w(path, io::BagCompression::kNone);
  if (!spec.tf_static.empty())
    w.WriteTransforms(io::kTfStaticTopic, spec.tf_static, kBagStart, true);
  for (const ImuStream& imu : spec.imus) {
    for (int k = 0; k * (1.0 / imu.rate) <= spec.seconds; ++k) {
      ImuSample s;
      s.time = kBagStart + k / imu.rate;
      s.acc = Eigen::Vector3d(0.0, 0.0, imu.gravity);
      s.gyro = Eigen::Vector3d::Zero();
      w.WriteImu(imu.topic, s, imu.frame_id, imu.in_g ? 1.0 / io::kStandardGravity : 1.0);
    }
  }
  for (const LidarStream& l : spec.lidars) {
    for (int k = 0; 0.1 * (k + 1) <= spec.seconds; ++k) {
      const LidarScan scan = RingScan(kBagStart + 0.1 * k, l.all_around);
      if (l.livox) {
        w.WriteLivox(l.topic, scan, l.frame_id);
      } else {
        w.WritePointCloud2(l.topic, scan, l.frame_id);
      }
    }
  }
  w.Close();
}

inline io::FrameTransform Transform(const std::string& parent, const std::string& child,
                                    const Eigen::Vector3d& t, double yaw = 0.0) {
  io::FrameTransform f;
  f.parent = parent;
  f.child = child;
  f.T_parent_child.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.T_parent_child.translation() = t;
  return f;
}

}  // namespace ealio::lio::testing
