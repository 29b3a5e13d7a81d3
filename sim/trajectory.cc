#include "sim/trajectory.h"

#include <cmath>
#include <sstream>
#include <string>

#include "sim/constants.h"
#include "sim/jet.h"
#include "sim/random.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

void PathAt(const PathSpline& path, double s, double p[2], double tangent[2]) {
  Eigen::Vector2d pp, tt;
  path.Evaluate(s, &pp, &tt);
  p[0] = pp.x(), p[1] = pp.y(), tangent[0] = tt.x(), tangent[1] = tt.y();
}

void PathAt(const PathSpline& path, const Jet2& s, Jet2 p[2], Jet2 tangent[2]) {
  path.Evaluate(s, p, tangent);
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw SimError("trajectory: " + what);
}

std::string Metres(double x) {
  std::ostringstream s;
  s << x << " m";
  return s.str();
}

// The start's ramp shape, x in [0, 1]: 6x^5 - 15x^4 + 10x^3, zero first and second
// derivatives at both ends, so a speed scaled by it joins rest and motion C2 in distance.
template <typename T>
T Smootherstep(const T& x) {
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

// Its integral from 0 to x: x^6 - 3x^5 + 2.5x^4 (1/2 at x = 1).
template <typename T>
T SmootherstepIntegral(const T& x) {
  const T x4 = x * x * x * x;
  return x4 * (2.5 + x * (-3.0 + x));
}

}  // namespace

Trajectory::Trajectory(const TrajectoryParams& params, const TerrainParams& terrain,
                       std::uint64_t seed)
    : params_(params), terrain_(terrain), path_(params.waypoints) {
  Check(params.cruise_speed > 0.0, "cruise_speed must be positive");
  Check(params.speed_variation >= 0.0 && params.speed_variation < 1.0,
        "speed_variation must be in [0, 1)");
  Check(params.speed_period > 0.0, "speed_period must be positive");
  Check(params.static_duration >= 0.0, "static_duration must be >= 0");
  Check(params.accel_duration > 0.0, "accel_duration must be positive");
  Rng rng(seed);
  auto waves = [&](int n, double amplitude, double f_lo, double f_hi) {
    std::vector<Wave> w;
    for (int k = 0; k < n; ++k) {
      const double f = rng.Uniform(f_lo, f_hi);
      w.push_back({amplitude * rng.Uniform(0.5, 1.0) / n, 2.0 * kPi * f, rng.Uniform(0, 2 * kPi)});
    }
    return w;
  };
  if (params.style == MotionStyle::kWheeled) {
    // Chassis vibration of a wheeled robot on garden paths: a few Hz, millimetres, tenths of
    // a degree.
    wave_z_ = waves(3, params.vibration_height, 2.0, 7.0);
    wave_pitch_ = waves(3, DegToRad(params.vibration_angle), 1.5, 6.0);
    wave_roll_ = waves(3, DegToRad(params.vibration_angle), 1.5, 6.0);
  } else {
    // A walking operator: the step bob near 1.8 Hz and slow sway of the rig about all axes.
    wave_z_ = waves(2, params.bob_height, 1.6, 2.0);
    wave_yaw_ = waves(3, DegToRad(params.sway_angle), 0.15, 0.8);
    wave_pitch_ = waves(3, DegToRad(params.sway_angle), 0.2, 1.0);
    wave_roll_ = waves(3, DegToRad(params.sway_angle), 0.2, 1.0);
  }
  PlanStops();
}

// Speed after the static start: a smootherstep ramp to cruise (C2 in distance), then
// v = v_c (1 - var sin^2(pi w / P)); distance is the closed-form integral.
template <typename T>
T Trajectory::ProfileSpeedT(const T& t) const {
  using std::sin;
  const double vc = params_.cruise_speed, ta = params_.accel_duration;
  const T tr = t - params_.static_duration;
  if (Value(tr) <= 0.0) return T(0.0);
  if (Value(tr) < ta) {
    return vc * Smootherstep(tr / ta);
  }
  const T s = sin(kPi / params_.speed_period * (tr - ta));
  return vc * (1.0 - params_.speed_variation * s * s);
}

template <typename T>
T Trajectory::ProfileDistanceT(const T& t) const {
  using std::sin;
  const double vc = params_.cruise_speed, ta = params_.accel_duration;
  const double var = params_.speed_variation, period = params_.speed_period;
  const T tr = t - params_.static_duration;
  if (Value(tr) <= 0.0) return T(params_.start_distance);
  if (Value(tr) < ta) {
    return params_.start_distance + (vc * ta) * SmootherstepIntegral(tr / ta);
  }
  const T w = tr - ta;
  return params_.start_distance + 0.5 * vc * ta +
         vc * (w - var * (0.5 * w - period / (4.0 * kPi) * sin(2.0 * kPi / period * w)));
}

// The profile's distance increases after the static start, at no less than the slowest
// cruise speed after the ramp: bisect for the time it has driven `driven`.
double Trajectory::ProfileTimeAt(double driven) const {
  const double slowest = params_.cruise_speed * (1.0 - params_.speed_variation);
  double lo = params_.static_duration;
  double hi = params_.static_duration + params_.accel_duration + driven / slowest + 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (ProfileDistanceT(mid) - params_.start_distance < driven) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

// Each stop becomes a pause in the stop-free profile's clock: that clock slows with the
// smootherstep to a halt at the stop's distance, holds, and speeds up again. Driving the
// path by the paused clock keeps the speed profile, the path and the ramp shapes as they
// are, and leaves the time of everything after the stop shifted by its length.
void Trajectory::PlanStops() {
  const double ta = params_.accel_duration, length = path_.length();
  const double ramp_end = params_.static_duration + ta;
  double delay = 0.0;
  for (size_t k = 0; k < params_.stops.size(); ++k) {
    const StopParams& stop = params_.stops[k];
    const std::string name = "stops[" + std::to_string(k) + "]";
    Check(stop.duration > 0.0, name + ".duration must be positive");
    Check(stop.at >= 0.0 && stop.at < length, name + ".at (" + Metres(stop.at) +
                                                  ") is past the end of the path (" +
                                                  Metres(length) + " long)");
    double driven = std::fmod(stop.at - params_.start_distance, length);
    if (driven < 0.0) driven += length;
    const double tau = ProfileTimeAt(driven);
    const double earliest = ProfileDistanceT(ramp_end + 0.5 * ta) - params_.start_distance;
    Check(tau - 0.5 * ta >= ramp_end,
          name + ".at (" + Metres(stop.at) + ") is too early: its deceleration would begin " +
              "before the start's acceleration ends (stops need at least " + Metres(earliest) +
              " driven)");
    if (!stop_plans_.empty()) {
      Check(tau - stop_plans_.back().tau >= ta,
            name + " (at " + Metres(stop.at) + ") overlaps stops[" + std::to_string(k - 1) +
                "] (at " + Metres(params_.stops[k - 1].at) +
                "): stops must come in path order, far enough apart for both ramps");
    }
    stop_plans_.push_back({tau, tau - 0.5 * ta + delay, stop.duration});
    delay += ta + stop.duration;
  }
}

std::vector<StopWindow> Trajectory::StopWindows() const {
  const double ta = params_.accel_duration;
  std::vector<StopWindow> windows;
  for (const StopPlan& s : stop_plans_) {
    const double rest_begin = s.begin + ta, rest_end = rest_begin + s.duration;
    windows.push_back({s.begin, rest_begin, rest_end, rest_end + ta});
  }
  return windows;
}

template <typename T>
void Trajectory::WarpT(const T& t, T* tau, T* rate) const {
  const double ta = params_.accel_duration;
  double delay = 0.0;
  for (const StopPlan& s : stop_plans_) {
    const double rest_begin = s.begin + ta, rest_end = rest_begin + s.duration;
    const double tv = Value(t);
    if (tv < s.begin) break;
    if (tv < rest_begin) {  // slowing: the rate falls as the start's ramp rises
      const T x = (t - s.begin) / ta;
      *rate = 1.0 - Smootherstep(x);
      *tau = (s.tau - 0.5 * ta) + ta * (x - SmootherstepIntegral(x));
      return;
    }
    if (tv < rest_end) {  // exactly at rest: constant, so every derivative is zero
      *tau = T(s.tau);
      *rate = T(0.0);
      return;
    }
    if (tv < rest_end + ta) {
      const T x = (t - rest_end) / ta;
      *rate = Smootherstep(x);
      *tau = s.tau + ta * SmootherstepIntegral(x);
      return;
    }
    delay += ta + s.duration;
  }
  *tau = t - delay;
  *rate = T(1.0);
}

template <typename T>
T Trajectory::SpeedT(const T& t) const {
  if (stop_plans_.empty()) return ProfileSpeedT(t);
  T tau, rate;
  WarpT(t, &tau, &rate);
  return ProfileSpeedT(tau) * rate;
}

template <typename T>
T Trajectory::DistanceT(const T& t) const {
  if (stop_plans_.empty()) return ProfileDistanceT(t);
  T tau, rate;
  WarpT(t, &tau, &rate);
  return ProfileDistanceT(tau);
}

template <typename T>
T Trajectory::Waves(const std::vector<Wave>& waves, const T& t) const {
  using std::sin;
  T sum(0.0);
  for (const Wave& w : waves) sum = sum + w.amplitude * sin(w.omega * t + w.phase);
  return sum;
}

template <typename T>
void Trajectory::Evaluate(const T& t, T p[3], T euler[3]) const {
  using std::atan;
  using std::atan2;
  using std::cos;
  using std::sin;
  T xy[2], tangent[2];
  PathAt(path_, DistanceT(t), xy, tangent);
  // Motion scales with speed, so the static start is exactly at rest.
  const T activity = SpeedT(t) / params_.cruise_speed;
  const T yaw = atan2(tangent[1], tangent[0]) + activity * Waves(wave_yaw_, t);
  T gx, gy;
  TerrainGradient(terrain_, xy[0], xy[1], &gx, &gy);
  const T cy = cos(yaw), sy = sin(yaw);
  // The chassis lies on the terrain: nose up on a climb (negative pitch about y in ZYX),
  // left side up on a cross slope.
  const T pitch = -atan(gx * cy + gy * sy) + activity * Waves(wave_pitch_, t);
  const T roll = atan(-gx * sy + gy * cy) + activity * Waves(wave_roll_, t);
  p[0] = xy[0];
  p[1] = xy[1];
  p[2] =
      TerrainHeight(terrain_, xy[0], xy[1]) + params_.mount_height + activity * Waves(wave_z_, t);
  euler[0] = yaw, euler[1] = pitch, euler[2] = roll;
}

double Trajectory::Distance(double t) const { return DistanceT(t); }

Eigen::Isometry3d Trajectory::Pose(double t) const {
  double p[3], e[3];
  Evaluate(t, p, e);
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.linear() = (Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
  T_world_body.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T_world_body;
}

Kinematics Trajectory::Evaluate(double t) const {
  Jet2 p[3], e[3];
  Evaluate(Jet2(t, 1.0, 0.0), p, e);
  Kinematics k;
  k.time = t;
  k.q_world_body = Eigen::AngleAxisd(e[0].v, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(e[1].v, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(e[2].v, Eigen::Vector3d::UnitX());
  for (int i = 0; i < 3; ++i) {
    k.p_world[i] = p[i].v;
    k.v_world[i] = p[i].d;
    k.a_world[i] = p[i].dd;
  }
  // Body rates of R = Rz(yaw) Ry(pitch) Rx(roll):
  //   w = [droll - dyaw sin(pitch), dpitch cos(roll) + dyaw cos(pitch) sin(roll),
  //        -dpitch sin(roll) + dyaw cos(pitch) cos(roll)],
  // evaluated on jets so that its derivative (the angular acceleration) comes too.
  const Jet2 dyaw(e[0].d, e[0].dd, 0.0), dpitch(e[1].d, e[1].dd, 0.0), droll(e[2].d, e[2].dd, 0.0);
  const Jet2 sp = sin(e[1]), cp = cos(e[1]), sr = sin(e[2]), cr = cos(e[2]);
  const Jet2 w[3] = {droll - dyaw * sp, dpitch * cr + dyaw * cp * sr, dyaw * cp * cr - dpitch * sr};
  for (int i = 0; i < 3; ++i) {
    k.omega_body[i] = w[i].v;
    k.alpha_body[i] = w[i].d;
  }
  return k;
}

}  // namespace ealio::sim
