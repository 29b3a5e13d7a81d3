// The smooth part of the ground: a plane with slope plus long-wavelength undulations.
//   h(x, y) = h0 + s_x x + s_y y + sum_k A_k sin(2 pi (d_k . (x, y)) / lambda_k + phi_k)
// The ground mesh adds small-scale roughness to it; the robot's wheels follow this smooth
// part (they average the roughness out), so that the ground-truth motion stays C-infinity in
// the terrain and its derivatives are exact. Templated on the scalar so that the trajectory
// differentiates it with jets.
#pragma once

#include <cmath>
#include <vector>

namespace ealio::sim {

struct Undulation {
  double amplitude = 0.0;   // m
  double wavelength = 1.0;  // m
  double direction = 0.0;   // rad, of the wave vector in the xy plane
  double phase = 0.0;       // rad
};

struct TerrainParams {
  double base_height = 0.0;
  double slope_x = 0.0;  // dh/dx
  double slope_y = 0.0;  // dh/dy
  std::vector<Undulation> undulations;
};

template <typename T>
T TerrainHeight(const TerrainParams& p, const T& x, const T& y) {
  using std::sin;
  T h = p.base_height + p.slope_x * x + p.slope_y * y;
  for (const Undulation& u : p.undulations) {
    const double k = 2.0 * 3.14159265358979323846 / u.wavelength;
    h = h +
        u.amplitude * sin(k * (std::cos(u.direction) * x + std::sin(u.direction) * y) + u.phase);
  }
  return h;
}

// The gradient (dh/dx, dh/dy) of TerrainHeight.
template <typename T>
void TerrainGradient(const TerrainParams& p, const T& x, const T& y, T* gx, T* gy) {
  using std::cos;
  *gx = T(p.slope_x);
  *gy = T(p.slope_y);
  for (const Undulation& u : p.undulations) {
    const double k = 2.0 * 3.14159265358979323846 / u.wavelength;
    const double cd = std::cos(u.direction), sd = std::sin(u.direction);
    const T c = cos(k * (cd * x + sd * y) + u.phase);
    *gx = *gx + (u.amplitude * k * cd) * c;
    *gy = *gy + (u.amplitude * k * sd) * c;
  }
}

}  // namespace ealio::sim
