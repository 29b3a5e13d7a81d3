#include "sim/path_spline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGlX[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                            0.9061798459386640};
constexpr double kGlW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                            0.2369268850561891, 0.2369268850561891};

}  // namespace

// An interpolating cubic overshoots where a long chord meets a short one (a 60 m straight
// into a 2 m U-turn swings 5 m wide, through a tunnel wall). Knots at most kMaxKnotSpacing
// apart keep neighbouring chords comparable, so the path stays near the polyline the scene
// author drew.
std::vector<Eigen::Vector2d> PathSpline::Knots(const std::vector<Eigen::Vector2d>& waypoints,
                                               std::vector<int>* owners) {
  const int n = static_cast<int>(waypoints.size());
  if (n < 3) throw SimError("trajectory: a closed path needs at least 3 waypoints");
  std::vector<Eigen::Vector2d> knots;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d a = waypoints[k], b = waypoints[(k + 1) % n];
    if ((b - a).norm() < 1e-3) {
      throw SimError("trajectory: waypoints " + std::to_string(k) + " and " +
                     std::to_string((k + 1) % n) + " coincide");
    }
    const int pieces = static_cast<int>(std::ceil((b - a).norm() / kMaxKnotSpacing));
    for (int i = 0; i < pieces; ++i) {
      knots.push_back(a + (b - a) * (double(i) / pieces));
      owners->push_back(k);
    }
  }
  return knots;
}

PathSpline::PathSpline(const std::vector<Eigen::Vector2d>& waypoint_list) {
  const std::vector<Eigen::Vector2d> waypoints = Knots(waypoint_list, &owner_);
  const int n = static_cast<int>(waypoints.size());
  std::vector<double> h(n);
  for (int k = 0; k < n; ++k) h[k] = (waypoints[(k + 1) % n] - waypoints[k]).norm();
  // Periodic spline: h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (slope_k -
  // slope_{k-1}), solved for the second derivatives M (cyclic, so a small dense system).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs(n, 2);
  for (int k = 0; k < n; ++k) {
    const int km = (k + n - 1) % n, kp = (k + 1) % n;
    A(k, km) += h[km];
    A(k, k) += 2.0 * (h[km] + h[k]);
    A(k, kp) += h[k];
    const Eigen::Vector2d slope = (waypoints[kp] - waypoints[k]) / h[k];
    const Eigen::Vector2d slope_m = (waypoints[k] - waypoints[km]) / h[km];
    rhs.row(k) = 6.0 * (slope - slope_m).transpose();
  }
  const Eigen::MatrixXd M = A.partialPivLu().solve(rhs);
  segments_.resize(n);
  for (int k = 0; k < n; ++k) {
    const int kp = (k + 1) % n;
    const Eigen::Vector2d m0 = M.row(k).transpose(), m1 = M.row(kp).transpose();
    Segment& s = segments_[k];
    s.h = h[k];
    s.p = waypoints[k];
    s.c = 0.5 * m0;
    s.d = (m1 - m0) / (6.0 * h[k]);
    s.b = (waypoints[kp] - waypoints[k]) / h[k] - h[k] * (2.0 * m0 + m1) / 6.0;
  }
  table_.assign(static_cast<size_t>(n) * kSub + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    for (int q = 0; q < kSub; ++q) {
      const double a = h[k] * q / kSub, b = h[k] * (q + 1) / kSub;
      table_[k * kSub + q + 1] = table_[k * kSub + q] + ArcLength(k, a, b);
    }
  }
  total_length_ = table_.back();
  waypoint_s_.assign(waypoint_list.size(), 0.0);
  for (int k = n - 1; k >= 0; --k) waypoint_s_[owner_[k]] = table_[k * kSub];
}

Eigen::Vector2d PathSpline::Derivative(int k, double tau) const {
  const Segment& s = segments_[k];
  return s.b + tau * (2.0 * s.c + 3.0 * tau * s.d);
}

double PathSpline::ArcLength(int k, double tau0, double tau1) const {
  const double mid = 0.5 * (tau0 + tau1), half = 0.5 * (tau1 - tau0);
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) sum += kGlW[i] * Derivative(k, mid + half * kGlX[i]).norm();
  return half * sum;
}

void PathSpline::Locate(double s, int* k, double* tau) const {
  s = std::fmod(s, total_length_);
  if (s < 0.0) s += total_length_;
  const auto it = std::upper_bound(table_.begin(), table_.end(), s);
  const int idx =
      std::clamp(static_cast<int>(it - table_.begin()) - 1, 0, static_cast<int>(table_.size()) - 2);
  *k = idx / kSub;
  const int q = idx % kSub;
  const double h = segments_[*k].h;
  const double a = h * q / kSub, b = h * (q + 1) / kSub;
  const double remaining = s - table_[idx];
  // Newton on arc(a, tau) = remaining from the linear guess; the sub-interval is short and
  // the speed |S'| smooth, so two steps reach rounding error.
  double t = a + (b - a) * remaining / std::max(table_[idx + 1] - table_[idx], 1e-300);
  for (int it_n = 0; it_n < 3; ++it_n) {
    t -= (ArcLength(*k, a, t) - remaining) / Derivative(*k, t).norm();
  }
  *tau = std::clamp(t, a, b);
}

// kappa = (S' x S'') / |S'|^3 in the spline's parameter; d kappa / ds = (d kappa / dtau) / |S'|.
double PathSpline::CurvatureAt(int k, double tau, double* dcurvature_ds) const {
  const Segment& g = segments_[k];
  const Eigen::Vector2d d1 = Derivative(k, tau), d2 = 2.0 * g.c + 6.0 * tau * g.d, d3 = 6.0 * g.d;
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  const double speed = d1.norm(), speed3 = speed * speed * speed;
  const double kappa = cross(d1, d2) / speed3;
  if (dcurvature_ds) {
    const double dkappa_dtau =
        cross(d1, d3) / speed3 - 3.0 * cross(d1, d2) * d1.dot(d2) / (speed3 * speed * speed);
    *dcurvature_ds = dkappa_dtau / speed;
  }
  return kappa;
}

double PathSpline::Curvature(double s, double* dcurvature_ds) const {
  int k;
  double tau;
  Locate(s, &k, &tau);
  return CurvatureAt(k, tau, dcurvature_ds);
}

std::vector<PathSpline::Sample> PathSpline::Samples(int per_piece) const {
  std::vector<Sample> out;
  for (size_t k = 0; k < segments_.size(); ++k) {
    const double h = segments_[k].h;
    for (int q = 0; q < kSub; ++q) {
      const double a = h * q / kSub, b = h * (q + 1) / kSub;
      for (int i = 0; i < per_piece; ++i) {
        const double tau = a + (b - a) * i / per_piece;
        Sample sample;
        sample.s = table_[k * kSub + q] + ArcLength(static_cast<int>(k), a, tau);
        sample.curvature = CurvatureAt(static_cast<int>(k), tau, &sample.dcurvature);
        out.push_back(sample);
      }
    }
  }
  return out;
}

int PathSpline::WaypointBefore(double s) const {
  int k;
  double tau;
  Locate(s, &k, &tau);
  return owner_[k];
}

void PathSpline::Evaluate(double s, Eigen::Vector2d* p, Eigen::Vector2d* tangent) const {
  int k;
  double tau;
  Locate(s, &k, &tau);
  const Segment& g = segments_[k];
  *p = g.p + tau * (g.b + tau * (g.c + tau * g.d));
  *tangent = Derivative(k, tau).normalized();
}

void PathSpline::Evaluate(const Jet2& s, Jet2 p[2], Jet2 tangent[2]) const {
  int k;
  double tau;
  Locate(s.v, &k, &tau);
  const Segment& g = segments_[k];
  // tau(s) is the inverse of the arc length g(tau): g' = |S'|, g'' = S'.S''/|S'|, so
  // dtau/ds = 1/g' and d2tau/ds2 = -g''/g'^3.
  const Eigen::Vector2d d1 = Derivative(k, tau);
  const Eigen::Vector2d d2 = 2.0 * g.c + 6.0 * tau * g.d;
  const double g1 = d1.norm();
  const double g2 = d1.dot(d2) / g1;
  const Jet2 u = Chain(s, tau, 1.0 / g1, -g2 / (g1 * g1 * g1));
  for (int i = 0; i < 2; ++i) {
    p[i] = g.p[i] + u * (g.b[i] + u * (g.c[i] + u * g.d[i]));
    tangent[i] = g.b[i] + u * (2.0 * g.c[i] + 3.0 * g.d[i] * u);
  }
}

}  // namespace ealio::sim
