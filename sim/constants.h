// Constants shared by the simulator.
#pragma once

namespace ealio::sim {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.80665;  // m/s^2, standard gravity (world z up: g = (0, 0, -9.80665))

inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace ealio::sim
