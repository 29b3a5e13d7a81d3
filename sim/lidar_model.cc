#include "sim/lidar_model.h"

#include <cmath>

#include "sim/constants.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

// VLP-16 timing (Velodyne manual): 16 firings 2.304 us apart in a 55.296 us cycle.
constexpr double kVlpCycle = 55.296e-6;
constexpr double kVlpFiring = 2.304e-6;
// Laser id -> elevation (deg) in the VLP-16 firing order.
constexpr double kVlpElevation[16] = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};

Eigen::Vector3d Direction(double azimuth, double elevation) {
  const double ce = std::cos(elevation);
  return {ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation)};
}

Beam AviaBeam(const LidarModelParams& m, std::int64_t g) {
  const double t = static_cast<double>(g) / m.point_rate;
  const int line = static_cast<int>(g % m.lines);
  const double w1 = 2.0 * kPi * m.prism_hz_1 * t, w2 = 2.0 * kPi * m.prism_hz_2 * t;
  // Rosette in the unit disk: (cos w1 t + cos w2 t, -sin w1 t - sin w2 t) / 2.
  const double u = 0.5 * (std::cos(w1) + std::cos(w2));
  const double v = -0.5 * (std::sin(w1) + std::sin(w2));
  const double spread = 0.5 * (m.lines - 1) * m.line_spacing;
  const double half_h = 0.5 * m.fov_horizontal;
  const double half_v = 0.5 * (m.fov_up - m.fov_down) - spread;
  const double centre_v = 0.5 * (m.fov_up + m.fov_down);
  const double offset = (line - 0.5 * (m.lines - 1)) * m.line_spacing;
  Beam b;
  b.dir = Direction(DegToRad(u * half_h), DegToRad(centre_v + v * half_v + offset));
  b.time = t;
  b.line = static_cast<std::uint8_t>(line);
  return b;
}

Beam Mid360Beam(const LidarModelParams& m, std::int64_t g) {
  const double t = static_cast<double>(g) / m.point_rate;
  const int line = static_cast<int>(g % m.lines);
  // Each line sweeps the azimuth once per frame, the lines a quarter turn apart; elevation
  // oscillates by two incommensurate motions, so the coverage fills in over frames.
  const double az = 2.0 * kPi * (m.frame_rate * t + static_cast<double>(line) / m.lines);
  const double osc = 0.6 * std::sin(2.0 * kPi * 233.7 * t + line) +
                     0.4 * std::sin(2.0 * kPi * 57.1 * t + 2.0 * line);
  const double centre = 0.5 * (m.fov_up + m.fov_down), half = 0.5 * (m.fov_up - m.fov_down);
  Beam b;
  b.dir = Direction(az, DegToRad(centre + half * osc));
  b.time = t;
  b.line = static_cast<std::uint8_t>(line);
  return b;
}

Beam Vlp16Beam(const LidarModelParams& m, std::int64_t frame, std::int64_t i) {
  const std::int64_t firing = i / 16;
  const int laser = static_cast<int>(i % 16);
  Beam b;
  b.time = frame / m.frame_rate + firing * kVlpCycle + laser * kVlpFiring;
  // The head spins clockwise seen from above at frame_rate revolutions per second.
  const double az = -2.0 * kPi * m.frame_rate * b.time;
  b.dir = Direction(az, DegToRad(kVlpElevation[laser]));
  b.line = static_cast<std::uint8_t>((kVlpElevation[laser] + 15) / 2);  // ring, bottom up
  return b;
}

}  // namespace

LidarModelParams AviaModel() { return LidarModelParams(); }

LidarModelParams Mid360Model() {
  LidarModelParams m;
  m.name = "mid360";
  m.type = LidarType::kMid360;
  m.point_rate = 200000.0;
  m.lines = 4;
  m.fov_horizontal = 360.0;
  m.fov_up = 52.0;
  m.fov_down = -7.0;
  m.blind_range = 0.1;
  m.max_range = 70.0;
  m.range_at_10pct = 40.0;
  m.range_sigma = 0.02;
  return m;
}

LidarModelParams Vlp16Model() {
  LidarModelParams m;
  m.name = "vlp16";
  m.type = LidarType::kVlp16;
  m.point_rate = 16.0 / kVlpCycle;
  m.lines = 16;
  m.fov_horizontal = 360.0;
  m.fov_up = 15.0;
  m.fov_down = -15.0;
  m.blind_range = 0.5;
  m.max_range = 100.0;
  m.range_at_10pct = 80.0;
  m.range_sigma = 0.03;
  return m;
}

LidarModelParams LidarPresetByName(const std::string& name) {
  if (name == "avia") return AviaModel();
  if (name == "mid360") return Mid360Model();
  if (name == "vlp16" || name == "velodyne") return Vlp16Model();
  throw SimError("unknown LiDAR model '" + name + "' (known: avia, mid360, vlp16)");
}

std::int64_t PointsPerFrame(const LidarModelParams& m) {
  if (m.type == LidarType::kVlp16) {
    return 16 * static_cast<std::int64_t>(std::floor(1.0 / (m.frame_rate * kVlpCycle)));
  }
  return static_cast<std::int64_t>(std::llround(m.point_rate / m.frame_rate));
}

Beam BeamOf(const LidarModelParams& m, std::int64_t frame, std::int64_t i) {
  const std::int64_t g = frame * PointsPerFrame(m) + i;
  switch (m.type) {
    case LidarType::kAvia:
      return AviaBeam(m, g);
    case LidarType::kMid360:
      return Mid360Beam(m, g);
    case LidarType::kVlp16:
      return Vlp16Beam(m, frame, i);
  }
  return AviaBeam(m, g);
}

}  // namespace ealio::sim
