// LiDAR models: the scan pattern (beam direction, line and time of every point) and the
// return model (blind zone, range, range noise, losses by incidence angle and distance).
//
// Point g of a sequence (counted from t = 0) is fired at t_g = g / point_rate, except for
// the VLP-16 whose firing sequence has its own timing. Frame k holds the points fired in
// [k / frame_rate, (k + 1) / frame_rate).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace ealio::sim {

enum class LidarType { kAvia, kMid360, kVlp16 };

struct LidarModelParams {
  std::string name = "avia";
  LidarType type = LidarType::kAvia;
  double frame_rate = 10.0;      // Hz
  double point_rate = 240000.0;  // points/s
  int lines = 6;
  double fov_horizontal = 70.4;   // deg (full); 360 for spinning models
  double fov_up = 38.6;           // deg, elevation limits
  double fov_down = -38.6;        // deg
  double blind_range = 1.0;       // m: nothing closer returns (and such a surface occludes)
  double max_range = 450.0;       // m
  double range_at_10pct = 190.0;  // m, detection range on a 10 % reflectivity target
  double range_sigma = 0.02;      // m, 1-sigma range noise
  double max_incidence = 85.0;    // deg: grazing returns beyond this are lost
  double dropout = 0.002;         // probability of a lost return anywhere
  // Avia rosette: the direction is the sum of two counter-rotating unit vectors (a Risley
  // prism pair), frequencies in Hz with an irrational-like ratio so the pattern does not
  // repeat within a frame; the 6 lines are offset by `line_spacing` deg across the field.
  double prism_hz_1 = 96.2;
  double prism_hz_2 = -61.7;
  double line_spacing = 1.2;  // deg
};

LidarModelParams AviaModel();
LidarModelParams Mid360Model();
LidarModelParams Vlp16Model();
// By name ("avia", "mid360", "vlp16"); throws SimError for another.
LidarModelParams LidarPresetByName(const std::string& name);

struct Beam {
  Eigen::Vector3d dir = Eigen::Vector3d::UnitX();  // unit, LiDAR frame (x forward, z up)
  double time = 0.0;                               // s from the sequence start
  std::uint8_t line = 0;
};

// Number of points the model fires per frame.
std::int64_t PointsPerFrame(const LidarModelParams& model);
// The beam of the i-th point of frame k.
Beam BeamOf(const LidarModelParams& model, std::int64_t frame, std::int64_t i);

}  // namespace ealio::sim
