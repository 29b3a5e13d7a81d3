#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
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

constexpr char kErrorPrefix[] = "trajectory: ";

void Check(bool ok, const std::string& what) {
  if (!ok) throw SimError(kErrorPrefix + what);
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

double SmootherstepSlope(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
double SmootherstepCurve(double x) { return x * (60.0 + x * (-180.0 + 120.0 * x)); }

// The smootherstep's peak slope 15/8 and peak second derivative 10/sqrt(3): a speed change
// dv over a ramp of T s peaks at 1.875 dv/T in acceleration, 5.77 dv/T^2 in jerk.
constexpr double kRampPeakSlope = 1.875;
constexpr double kRampPeakCurve = 5.773502691896258;

// tau(u), the inverse of a map with du/dtau = 1 + g, from its value and g, g' at tau.
double InverseOf(double /*u*/, double tau, double /*d1*/, double /*d2*/) { return tau; }
Jet2 InverseOf(const Jet2& u, double tau, double d1, double d2) { return Chain(u, tau, d1, d2); }

std::string Point(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << "]";
  return s.str();
}

}  // namespace

std::string TrajectoryErrorReason(const SimError& e) {
  const std::string what = e.what(), prefix = kErrorPrefix;
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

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
  limits_ = LimitsFor(params.style);
  const std::string style = StyleName(params.style);
  Check(params.cruise_speed <= limits_.speed,
        "speed (" + std::to_string(params.cruise_speed) + " m/s) is above the " + style +
            " platform's top speed (" + std::to_string(limits_.speed) + " m/s)");
  const double ta = params.accel_duration, vc = params.cruise_speed;
  Check(kRampPeakSlope * vc / ta <= limits_.longitudinal_acceleration &&
            kRampPeakCurve * vc / (ta * ta) <= limits_.jerk,
        "accel_duration (" + std::to_string(ta) + " s) is too short for the " + style +
            " platform to reach the speed (or stop) within its acceleration and jerk limits");
  yaw_budget_ = 0.95 * limits_.yaw_rate - YawDisturbanceBound();
  Check(yaw_budget_ > 0.25 * limits_.yaw_rate,
        "the sway alone turns the rig at up to " + std::to_string(YawDisturbanceBound()) +
            " rad/s, too close to the " + style + " platform's yaw-rate limit (" +
            std::to_string(limits_.yaw_rate) + " rad/s); lower sway_angle");
  const std::vector<PathSpline::Sample> samples = path_.Samples();
  CheckTurnRadius(samples);
  // Ramps designed for half the limits hold them in all but odd cases (a turn right after
  // the start); those get longer ramps until they do.
  double ramp_scale = 1.0;
  for (int attempt = 0;; ++attempt, ramp_scale *= 1.5) {
    PlanTurns(samples, ramp_scale);
    if (TurnsKeepLimits()) break;
    Check(attempt < 8, "cannot slow for its turns within the " + style + " platform's limits");
  }
  PlanStops();
}

// The yaw rate the disturbance adds to the path's, at most: the sway about the vertical,
// and the roll's share through the pitch (w_z = dyaw - droll sin(pitch)), each scaled by
// the activity (speed / cruise), whose own rate is at most the ramps'.
double Trajectory::YawDisturbanceBound() const {
  const double activity_rate = std::max(kRampPeakSlope / params_.accel_duration,
                                        kPi * params_.speed_variation / params_.speed_period) +
                               limits_.longitudinal_acceleration / params_.cruise_speed;
  auto rate = [&](const std::vector<Wave>& waves) {
    double sum = 0.0;
    for (const Wave& w : waves) sum += std::abs(w.amplitude) * (w.omega + activity_rate);
    return sum;
  };
  double slope = std::hypot(terrain_.slope_x, terrain_.slope_y);
  for (const Undulation& u : terrain_.undulations) {
    slope += std::abs(u.amplitude) * 2.0 * kPi / u.wavelength;
  }
  double pitch = std::atan(slope);
  for (const Wave& w : wave_pitch_) pitch += std::abs(w.amplitude);
  return rate(wave_yaw_) + std::sin(std::min(pitch, 0.5 * kPi)) * rate(wave_roll_);
}

// No speed makes a turn tighter than the platform's minimum radius drivable: refuse it,
// naming the waypoints around it (a cusp or a reversal of the spline shows as a radius near
// zero there).
void Trajectory::CheckTurnRadius(const std::vector<PathSpline::Sample>& samples) {
  size_t worst = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (std::abs(samples[i].curvature) > std::abs(samples[worst].curvature)) worst = i;
  }
  const double max_curvature = std::abs(samples[worst].curvature);
  min_turn_radius_ = 1.0 / max_curvature;
  if (min_turn_radius_ >= limits_.min_turn_radius) return;
  const double tight = 1.0 / limits_.min_turn_radius;
  const size_t n = samples.size();
  size_t lo = worst, hi = worst;
  double turned = 0.0;
  for (size_t k = 0; k < n && std::abs(samples[(lo + n - 1) % n].curvature) > tight; ++k) {
    lo = (lo + n - 1) % n;
  }
  for (size_t k = 0; k < n && std::abs(samples[(hi + 1) % n].curvature) > tight; ++k) {
    hi = (hi + 1) % n;
  }
  for (size_t i = lo; i != hi; i = (i + 1) % n) {
    double ds = samples[(i + 1) % n].s - samples[i].s;
    if (ds < 0.0) ds += path_.length();
    turned += samples[i].curvature * ds;
  }
  // A reversal at a waypoint (a hairpin drawn as out, tip, back) is named by the waypoints
  // on either side of the tip, wherever the spline's cusp falls next to it.
  const int m = path_.waypoint_count();
  int first = path_.WaypointBefore(samples[lo].s);
  int last = (path_.WaypointBefore(samples[hi].s) + 1) % m;
  for (int w = 0; w < m; ++w) {
    const double gap = std::remainder(path_.WaypointDistance(w) - samples[worst].s, path_.length());
    if (std::abs(gap) < 1.5) first = (w + m - 1) % m, last = (w + 1) % m;
  }
  std::ostringstream s;
  s << std::setprecision(2) << "the path "
    << (std::abs(turned) > DegToRad(120.0) ? "reverses" : "turns too tightly")
    << " between waypoints " << first << " " << Point(params_.waypoints[first]) << " and " << last
    << " " << Point(params_.waypoints[last]) << " (turn radius " << min_turn_radius_ << " m, the "
    << StyleName(params_.style) << " platform's minimum is " << limits_.min_turn_radius << " m)";
  Check(false, s.str());
}

// The ramp length (in the profile's clock) for a slowing by the factor 1 / (1 + c) from
// `speed`. With the rate r = 1 / (1 + c S(x)) over a ramp of L s, the acceleration is
// speed c S'(x) r^3 / L and the jerk speed (3 c^2 S'^2 r^5 - c S'' r^4) / L^2 (plus the
// profile's own, small): scan x for their peaks and size L for half of each limit.
double Trajectory::RampLength(double c, double speed, double ramp_scale) const {
  double peak_a = 0.0, peak_j = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double x = i / 200.0, r = 1.0 / (1.0 + c * Smootherstep(x));
    const double s1 = SmootherstepSlope(x), s2 = SmootherstepCurve(x);
    peak_a = std::max(peak_a, c * s1 * r * r * r);
    peak_j = std::max(peak_j, std::abs(3.0 * c * c * s1 * s1 - c * s2 / r) * std::pow(r, 5));
  }
  const double by_a = speed * peak_a / (0.5 * limits_.longitudinal_acceleration);
  const double by_j = std::sqrt(speed * peak_j / (0.5 * limits_.jerk));
  return ramp_scale * std::max({by_a, by_j, 1.0});
}

// A driver slows for a turn: wherever the profile's speed would break the lateral
// acceleration, the path's yaw-rate budget or the yaw acceleration (speed^2 dkappa/ds) on
// the path's curvature, the profile's clock runs slow (TurnZone) so that the speed there is
// at most 0.9 of what the turn allows, easing in and out over ramps sized for the
// longitudinal acceleration and jerk limits. A path that keeps the limits everywhere gets
// no zone and drives exactly as the plain profile does. Planned per pass over the loop,
// since the speed variation differs between passes, up to the horizon.
void Trajectory::PlanTurns(const std::vector<PathSpline::Sample>& samples, double ramp_scale) {
  zones_.clear();
  const double vc = params_.cruise_speed, length = path_.length();
  const double lat = limits_.lateral_acceleration, alpha = limits_.yaw_acceleration;
  auto allowed = [&](const PathSpline::Sample& p, double alpha_share) {
    const double k = std::abs(p.curvature), dk = std::abs(p.dcurvature);
    double v = std::numeric_limits<double>::infinity();
    if (k > 0.0) v = std::min({v, std::sqrt(lat / k), yaw_budget_ / k});
    if (dk > 0.0) v = std::min(v, std::sqrt(alpha_share * alpha / dk));
    return v;
  };
  // Runs of samples where the cruise speed is too fast, as (start, end) indices, one sample
  // wider on each side so that the curvature between samples is covered.
  const size_t n = samples.size();
  std::vector<bool> fast(n);
  for (size_t i = 0; i < n; ++i) fast[i] = allowed(samples[i], 1.0) < vc;
  if (std::find(fast.begin(), fast.end(), true) == fast.end()) return;
  if (std::find(fast.begin(), fast.end(), false) == fast.end()) fast[0] = false;  // one run
  struct Run {
    double offset, length, allowed, target;  // m driven from the start to it, m long, m/s
  };
  std::vector<Run> runs;
  size_t begin = 0;
  while (begin < n && fast[begin]) ++begin;  // a run across s = 0 is one run
  for (size_t k = 0; k < n; ++k) {
    const size_t i = (begin + k) % n;
    if (!fast[i] || (k > 0 && fast[(i + n - 1) % n])) continue;
    size_t j = i;
    Run run{0.0, 0.0, std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
    for (; fast[j % n] && j < i + n; ++j) {
      run.allowed = std::min(run.allowed, allowed(samples[j % n], 1.0));
      run.target = std::min(run.target, 0.9 * allowed(samples[j % n], 0.7));
    }
    const double s0 = samples[(i + n - 1) % n].s, s1 = samples[j % n].s;
    run.offset = std::fmod(s0 - params_.start_distance + 2.0 * length, length);
    run.length = std::fmod(s1 - s0 + 2.0 * length, length);
    runs.push_back(run);
  }
  std::sort(runs.begin(), runs.end(),
            [](const Run& a, const Run& b) { return a.offset < b.offset; });
  for (int lap = 0;; ++lap) {
    for (const Run& run : runs) {
      const double driven = lap * length + run.offset;
      const double b0 = ProfileTimeAt(driven), b1 = ProfileTimeAt(driven + run.length);
      if (b0 > params_.horizon) return;
      double speed = 0.0;
      for (int q = 0; q <= 8; ++q) speed = std::max(speed, ProfileSpeedT(b0 + (b1 - b0) * q / 8));
      if (speed <= run.allowed) continue;
      AddZone({0.0, b0, b1, 0.0, speed / run.target - 1.0, speed, 0.0}, ramp_scale);
    }
  }
}

// Appends a zone with its ramps, merging it into the zones before whose ramps it overlaps
// (one slow stretch at the slower of their rates).
void Trajectory::AddZone(TurnZone zone, double ramp_scale) {
  auto ramps = [&](TurnZone* z) {
    const double ramp = RampLength(z->c, z->speed, ramp_scale);
    z->a = std::max(z->b0 - ramp, params_.static_duration);
    z->e = z->b1 + ramp;
  };
  ramps(&zone);
  while (!zones_.empty() && zone.a < zones_.back().e) {
    const TurnZone& prev = zones_.back();
    zone.b0 = prev.b0;
    zone.c = std::max(zone.c, prev.c);
    zone.speed = std::max(zone.speed, prev.speed);
    zones_.pop_back();
    ramps(&zone);
  }
  zone.delay = 0.0;
  if (!zones_.empty()) {
    const TurnZone& prev = zones_.back();
    zone.delay = prev.delay + prev.c * (0.5 * (prev.b0 - prev.a) + (prev.b1 - prev.b0) +
                                        0.5 * (prev.e - prev.b1));
  }
  zones_.push_back(zone);
}

namespace {

// The zone's added time up to profile time tau (G), its rate g = dG/dtau and g'.
template <typename T>
T ZoneG(double a, double b0, double b1, double e, double c, const T& tau) {
  if (Value(tau) < a) return T(0.0);
  if (Value(tau) < b0) return c * (b0 - a) * SmootherstepIntegral((tau - a) / (b0 - a));
  if (Value(tau) < b1) return c * (0.5 * (b0 - a) + (tau - b0));
  const double flat = c * (0.5 * (b0 - a) + (b1 - b0));
  if (Value(tau) < e) {
    const T x = (tau - b1) / (e - b1);
    return flat + c * (e - b1) * (x - SmootherstepIntegral(x));
  }
  return T(flat + c * 0.5 * (e - b1));
}

template <typename T>
T ZoneRate(double a, double b0, double b1, double e, double c, const T& tau) {
  if (Value(tau) < a || Value(tau) >= e) return T(0.0);
  if (Value(tau) < b0) return c * Smootherstep((tau - a) / (b0 - a));
  if (Value(tau) < b1) return T(c);
  return c * (1.0 - Smootherstep((tau - b1) / (e - b1)));
}

double ZoneRateSlope(double a, double b0, double b1, double e, double c, double tau) {
  if (tau < a || tau >= e || (tau >= b0 && tau < b1)) return 0.0;
  if (tau < b0) return c * SmootherstepSlope((tau - a) / (b0 - a)) / (b0 - a);
  return -c * SmootherstepSlope((tau - b1) / (e - b1)) / (e - b1);
}

}  // namespace

double Trajectory::UOfTau(double tau) const {
  if (zones_.empty()) return tau;
  const auto it = std::upper_bound(zones_.begin(), zones_.end(), tau,
                                   [](double x, const TurnZone& z) { return x < z.a; });
  if (it == zones_.begin()) return tau;
  const TurnZone& z = *(it - 1);
  return tau + z.delay + ZoneG(z.a, z.b0, z.b1, z.e, z.c, tau);
}

// u = tau + delay + G(tau) rises at 1 + g >= 1: safeguarded Newton inside the zone.
double Trajectory::TauOfU(double u, const TurnZone** zone, double* offset) const {
  *zone = nullptr;
  *offset = 0.0;
  const auto it = std::upper_bound(zones_.begin(), zones_.end(), u,
                                   [](double x, const TurnZone& z) { return x < z.a + z.delay; });
  if (it == zones_.begin()) return u;
  const TurnZone& z = *(it - 1);
  const double added = ZoneG(z.a, z.b0, z.b1, z.e, z.c, z.e);
  if (u >= z.e + z.delay + added) {
    *offset = z.delay + added;
    return u - *offset;
  }
  double lo = z.a, hi = z.e, tau = std::clamp(u - z.delay, lo, hi);
  for (int i = 0; i < 100; ++i) {
    const double f = tau + z.delay + ZoneG(z.a, z.b0, z.b1, z.e, z.c, tau) - u;
    (f > 0.0 ? hi : lo) = tau;
    double next = tau - f / (1.0 + ZoneRate(z.a, z.b0, z.b1, z.e, z.c, tau));
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - tau) <= 1e-14 * std::max(1.0, std::abs(tau))) {
      tau = next;
      break;
    }
    tau = next;
  }
  *zone = &z;
  return tau;
}

template <typename T>
void Trajectory::TurnWarpT(const T& u, T* tau, T* rate) const {
  const TurnZone* z = nullptr;
  double offset = 0.0;
  const double tv = TauOfU(Value(u), &z, &offset);
  if (!z) {
    *tau = u - offset;
    *rate = T(1.0);
    return;
  }
  const double g = ZoneRate(z->a, z->b0, z->b1, z->e, z->c, tv);
  const double g1 = ZoneRateSlope(z->a, z->b0, z->b1, z->e, z->c, tv);
  const double r = 1.0 / (1.0 + g);
  *tau = InverseOf(u, tv, r, -g1 * r * r * r);
  *rate = 1.0 / (1.0 + ZoneRate(z->a, z->b0, z->b1, z->e, z->c, *tau));
}

// The ramps are where the design's margins could be eaten (by the profile's own
// acceleration, or a ramp cut short at the static start): sample them and check.
bool Trajectory::TurnsKeepLimits() const {
  for (const TurnZone& z : zones_) {
    for (int i = 0; i <= 80; ++i) {
      const double tau =
          i < 40 ? z.a + (z.b0 - z.a) * i / 40.0 : z.b1 + (z.e - z.b1) * (i - 41) / 39.0;
      const DrivenState d = DrivenFrom(
          [&](double u) {
            Jet2 t, r;
            TurnWarpT(Jet2(u, 1.0, 0.0), &t, &r);
            return ProfileDistanceT(t);
          },
          UOfTau(tau));
      if (std::abs(d.acceleration) > limits_.longitudinal_acceleration ||
          std::abs(d.jerk) > limits_.jerk ||
          std::abs(d.yaw_acceleration) > limits_.yaw_acceleration ||
          std::abs(d.lateral_acceleration) > limits_.lateral_acceleration ||
          std::abs(d.yaw_rate) > yaw_budget_) {
        return false;
      }
    }
  }
  return true;
}

DrivenState Trajectory::DrivenFrom(const std::function<Jet2(double)>& distance, double t) const {
  const double h = 1e-4;
  const Jet2 s = distance(t);
  DrivenState d;
  d.distance = s.v;
  d.speed = s.d;
  d.acceleration = s.dd;
  d.jerk = (distance(t + h).dd - distance(t - h).dd) / (2.0 * h);
  double dk = 0.0;
  d.curvature = path_.Curvature(s.v, &dk);
  d.yaw_rate = s.d * d.curvature;
  d.yaw_acceleration = s.dd * d.curvature + s.d * s.d * dk;
  d.lateral_acceleration = s.d * s.d * d.curvature;
  return d;
}

int Trajectory::SlowedTurns(double until) const {
  int count = 0;
  for (const TurnZone& z : zones_) count += z.a + z.delay < until ? 1 : 0;
  return count;
}

DrivenState Trajectory::Driven(double t) const {
  return DrivenFrom([&](double x) { return DistanceT(Jet2(x, 1.0, 0.0)); }, t);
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
  const double ramp_end = UOfTau(params_.static_duration + ta);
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
    const double tau = UOfTau(ProfileTimeAt(driven));
    const TurnZone* zone = nullptr;
    double offset = 0.0;
    const double earliest =
        ProfileDistanceT(TauOfU(ramp_end + 0.5 * ta, &zone, &offset)) - params_.start_distance;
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

// Real time t through the stops' clock (u) and the turns' (tau) to the profile; without
// stops or slowed turns each stage is skipped, not evaluated as the identity, so that such
// trajectories stay bit for bit what they were.
template <typename T>
T Trajectory::SpeedT(const T& t) const {
  if (stop_plans_.empty() && zones_.empty()) return ProfileSpeedT(t);
  T u = t, stop_rate(1.0);
  if (!stop_plans_.empty()) WarpT(t, &u, &stop_rate);
  if (zones_.empty()) return ProfileSpeedT(u) * stop_rate;
  T tau, turn_rate;
  TurnWarpT(u, &tau, &turn_rate);
  const T speed = ProfileSpeedT(tau) * turn_rate;
  return stop_plans_.empty() ? speed : speed * stop_rate;
}

template <typename T>
T Trajectory::DistanceT(const T& t) const {
  if (stop_plans_.empty() && zones_.empty()) return ProfileDistanceT(t);
  T u = t, stop_rate(1.0);
  if (!stop_plans_.empty()) WarpT(t, &u, &stop_rate);
  if (zones_.empty()) return ProfileDistanceT(u);
  T tau, turn_rate;
  TurnWarpT(u, &tau, &turn_rate);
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
