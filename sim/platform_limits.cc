#include "sim/platform_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/trajectory.h"

namespace ealio::sim {

PlatformLimits LimitsFor(MotionStyle style) {
  PlatformLimits l;
  if (style == MotionStyle::kWheeled) {
    // A field robot of the Clearpath class: the Jackal's datasheet top speed (2.0 m/s; the
    // Husky's is 1.0), the Husky's drive controller limits (husky_control/control.yaml:
    // 2.0 rad/s and 6.0 rad/s^2 about z, 3.0 m/s^2 along x). Sideways its tyres hold about
    // half of g on grass and gravel; the same 3.0 m/s^2 as along x stays well inside that.
    // No datasheet gives a jerk: 6 m/s^3 is the acceleration limit reached in 0.5 s. A
    // skid-steer robot can pivot on the spot, but on a path of radius below half its track
    // (the Husky's wheels are about 0.55 m apart) the inner wheels run backwards: it no
    // longer drives the path but spins about a point beside it. 0.3 m.
    l.speed = 2.0;
    l.yaw_rate = 2.0;
    l.yaw_acceleration = 6.0;
    l.lateral_acceleration = 3.0;
    l.longitudinal_acceleration = 3.0;
    l.jerk = 6.0;
    l.min_turn_radius = 0.3;
  } else {
    // A person walking with a rig: walking turns up to about 2-3 rad/s of trunk yaw in
    // studies of turning gait (faster only when spinning on the spot); the walk-to-run
    // transition near 2 m/s; starting and stopping a walk at about 1.5 m/s^2, and on a
    // curve a walker leans into no more than about 0.2 g. The jerk is the acceleration
    // limit reached in 0.5 s, and 0.5 m the tightest curve walked rather than stepped
    // around on the spot.
    l.speed = 2.0;
    l.yaw_rate = 2.5;
    l.yaw_acceleration = 8.0;
    l.lateral_acceleration = 2.0;
    l.longitudinal_acceleration = 1.5;
    l.jerk = 3.0;
    l.min_turn_radius = 0.5;
  }
  return l;
}

const char* StyleName(MotionStyle style) {
  return style == MotionStyle::kWheeled ? "wheeled" : "handheld";
}

MotionMaxima MeasureMotion(const Trajectory& trajectory, double duration, double step) {
  MotionMaxima m;
  m.min_turn_radius = trajectory.min_turn_radius();
  const int n = static_cast<int>(std::floor(duration / step + 1e-9));
  for (int i = 0; i <= n; ++i) {
    const double t = i * step;
    const Kinematics k = trajectory.Evaluate(t);
    const DrivenState d = trajectory.Driven(t);
    m.speed = std::max(m.speed, k.v_world.head<2>().norm());
    m.yaw_rate = std::max(m.yaw_rate, std::abs((k.q_world_body * k.omega_body).z()));
    m.horizontal_acceleration = std::max(m.horizontal_acceleration, k.a_world.head<2>().norm());
    m.yaw_acceleration = std::max(m.yaw_acceleration, std::abs(d.yaw_acceleration));
    m.lateral_acceleration = std::max(m.lateral_acceleration, std::abs(d.lateral_acceleration));
    m.longitudinal_acceleration = std::max(m.longitudinal_acceleration, std::abs(d.acceleration));
    m.jerk = std::max(m.jerk, std::abs(d.jerk));
  }
  return m;
}

std::string ExceededLimits(const MotionMaxima& m, const PlatformLimits& l) {
  std::ostringstream s;
  auto check = [&](const char* name, double value, double limit, const char* unit) {
    if (value <= limit) return;
    s << (s.tellp() > 0 ? ", " : "") << name << " " << value << " " << unit << " > " << limit;
  };
  check("speed", m.speed, l.speed, "m/s");
  check("yaw rate", m.yaw_rate, l.yaw_rate, "rad/s");
  check("yaw acceleration", m.yaw_acceleration, l.yaw_acceleration, "rad/s^2");
  check("lateral acceleration", m.lateral_acceleration, l.lateral_acceleration, "m/s^2");
  check("longitudinal acceleration", m.longitudinal_acceleration, l.longitudinal_acceleration,
        "m/s^2");
  check("jerk", m.jerk, l.jerk, "m/s^3");
  if (m.min_turn_radius < l.min_turn_radius) {
    s << (s.tellp() > 0 ? ", " : "") << "turn radius " << m.min_turn_radius << " m < "
      << l.min_turn_radius;
  }
  return s.str();
}

}  // namespace ealio::sim
