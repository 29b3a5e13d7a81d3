// A closed C2 path in the ground plane: the periodic cubic spline through waypoints (each
// chord split into pieces of at most kMaxKnotSpacing) with chord-length knots, reparameterised by
// arc length so that a speed profile along it is the robot's true speed.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/jet.h"

namespace ealio::sim {

class PathSpline {
 public:
  // Throws SimError for fewer than 3 waypoints or coincident consecutive waypoints.
  explicit PathSpline(const std::vector<Eigen::Vector2d>& waypoints);

  double length() const { return total_length_; }

  // Position and unit tangent at arc length s (wrapped to [0, length)).
  void Evaluate(double s, Eigen::Vector2d* p, Eigen::Vector2d* tangent) const;
  // The same with s a jet in time: the derivatives of position and of the (non-normalised)
  // tangent direction follow from the chain rule through the inverse of the arc-length map.
  void Evaluate(const Jet2& s, Jet2 p[2], Jet2 tangent[2]) const;

  // Signed curvature (1/m, positive turning left) at arc length s, and its derivative along
  // the path; both exact for the cubic piece that holds s.
  double Curvature(double s, double* dcurvature_ds = nullptr) const;
  struct Sample {
    double s, curvature, dcurvature;
  };
  // The curvature at `per_piece` points of each arc-length table interval (a few cm apart),
  // in order along the path from s = 0.
  std::vector<Sample> Samples(int per_piece = 8) const;
  // The waypoint where the chord holding arc length s (wrapped) begins, and the arc length
  // of waypoint i, in the order the waypoints were given.
  int WaypointBefore(double s) const;
  double WaypointDistance(int i) const { return waypoint_s_[i]; }
  int waypoint_count() const { return static_cast<int>(waypoint_s_.size()); }

 private:
  struct Segment {
    Eigen::Vector2d p, b, c, d;  // S(tau) = p + b tau + c tau^2 + d tau^3, tau in [0, h]
    double h;
  };
  Eigen::Vector2d Derivative(int k, double tau) const;
  double CurvatureAt(int k, double tau, double* dcurvature_ds) const;
  double ArcLength(int k, double tau0, double tau1) const;
  // Segment and local parameter at arc length s (wrapped).
  void Locate(double s, int* k, double* tau) const;

  // The knots and, for each, the waypoint whose chord it lies on.
  static std::vector<Eigen::Vector2d> Knots(const std::vector<Eigen::Vector2d>& waypoints,
                                            std::vector<int>* owners);

  static constexpr double kMaxKnotSpacing = 5.0;  // m
  static constexpr int kSub = 16;                 // arc-length table entries per segment
  std::vector<Segment> segments_;
  std::vector<double> table_;  // cumulative arc length at each sub-knot, size n*kSub + 1
  double total_length_ = 0.0;
  std::vector<int> owner_;          // per segment, the waypoint its chord begins at
  std::vector<double> waypoint_s_;  // arc length of each waypoint
};

}  // namespace ealio::sim
