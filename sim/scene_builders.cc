#include "sim/scene_builders.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/constants.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double Yaw(const Vector2d& d) { return std::atan2(d.y(), d.x()); }

void CheckSegment(const Vector2d& from, const Vector2d& to, const char* what) {
  if ((to - from).norm() < 1e-3) throw SimError(std::string(what) + ": from and to coincide");
}

}  // namespace

double GroundHeight(const HeightField& ground, const Vector2d& xy) {
  const double h = ground.HeightAt(xy.x(), xy.y());
  if (std::isfinite(h)) return h;
  return ground.empty() ? 0.0 : TerrainHeight(ground.params().terrain, xy.x(), xy.y());
}

void AddWall(const WallParams& p, const HeightField& ground, Scene* scene) {
  CheckSegment(p.from, p.to, "wall");
  const Vector2d mid = 0.5 * (p.from + p.to);
  const double z = GroundHeight(ground, mid) + p.base + 0.5 * p.height;
  scene->AddBox(Vector3d(mid.x(), mid.y(), z),
                Vector3d((p.to - p.from).norm(), p.thickness, p.height), Yaw(p.to - p.from),
                p.material);
}

void AddPostRow(const PostRowParams& p, const HeightField& ground, Scene* scene) {
  CheckSegment(p.from, p.to, "posts");
  if (!(p.spacing > 0.0)) throw SimError("posts: spacing must be positive");
  const double len = (p.to - p.from).norm();
  const int n = std::max(1, static_cast<int>(std::floor(len / p.spacing))) + 1;
  for (int k = 0; k < n; ++k) {
    const Vector2d xy = p.from + (p.to - p.from) * (static_cast<double>(k) / (n - 1));
    const double z = GroundHeight(ground, xy) + p.base;
    scene->AddCylinder(Vector3d(xy.x(), xy.y(), z), Vector3d::UnitZ(), p.radius, p.height, true,
                       p.material);
  }
  if (p.rail) {
    const double z0 = GroundHeight(ground, p.from) + p.base + p.height;
    const double z1 = GroundHeight(ground, p.to) + p.base + p.height;
    const Vector3d a(p.from.x(), p.from.y(), z0), b(p.to.x(), p.to.y(), z1);
    scene->AddCylinder(a, b - a, 1.2 * p.radius, (b - a).norm(), true, p.material);
  }
}

void AddVegetation(const VegetationParams& p, const HeightField& ground, Rng* rng, Scene* scene) {
  if (p.count < 0 || !(p.density >= 0.0) || !(p.leaf_size > 0.0)) {
    throw SimError("vegetation: count, density and leaf_size must be positive");
  }
  const bool trees = p.trunk_radius.y() > 0.0;
  std::vector<Vector2d> stems;
  const int max_attempts = 50 * std::max(1, p.count);
  const double c = std::cos(p.region.yaw), s = std::sin(p.region.yaw);
  // Dart throwing with a minimum spacing: stands look irregular but stems do not overlap.
  for (int attempt = 0; attempt < max_attempts && static_cast<int>(stems.size()) < p.count;
       ++attempt) {
    const double u = rng->Uniform(-0.5, 0.5) * p.region.size.x();
    const double v = rng->Uniform(-0.5, 0.5) * p.region.size.y();
    const Vector2d xy = p.region.center + Vector2d(c * u - s * v, s * u + c * v);
    bool free = true;
    for (const Vector2d& q : stems) free = free && (q - xy).norm() >= p.min_spacing;
    const double keep = p.clearance + (trees ? 0.0 : p.crown_radius.y());
    for (const Vector2d& q : p.keep_out) free = free && (q - xy).squaredNorm() >= keep * keep;
    if (free) stems.push_back(xy);
  }
  const Material leaf{p.leaf_reflectivity, p.return_prob};
  for (const Vector2d& xy : stems) {
    const double z0 = GroundHeight(ground, xy);
    const double h = rng->Uniform(p.height.x(), p.height.y());
    const double rc = rng->Uniform(p.crown_radius.x(), p.crown_radius.y());
    const double rv = p.crown_flatness * rc;
    Vector3d centre(xy.x(), xy.y(), z0 + (trees ? h + 0.6 * rv : std::max(rv, h)));
    if (trees) {
      const double rt = rng->Uniform(p.trunk_radius.x(), p.trunk_radius.y());
      // The trunk reaches into the crown, where the branches start.
      scene->AddCylinder(Vector3d(xy.x(), xy.y(), z0 - 0.2), Vector3d::UnitZ(), rt, h + rv + 0.2,
                         true, p.trunk);
    }
    // Scatterers uniformly in the crown ellipsoid (rejection sampling in its bounding box).
    const int n = static_cast<int>(std::round(p.density * 4.0 / 3.0 * kPi * rc * rc * rv));
    for (int k = 0; k < n;) {
      const Vector3d e(rng->Uniform(-1, 1), rng->Uniform(-1, 1), rng->Uniform(-1, 1));
      if (e.squaredNorm() > 1.0) continue;
      scene->AddSphere(centre + Vector3d(rc * e.x(), rc * e.y(), rv * e.z()),
                       p.leaf_size * rng->Uniform(0.6, 1.4), leaf);
      ++k;
    }
  }
}

void AddTunnel(const TunnelParams& p, const HeightField& ground, Scene* scene) {
  CheckSegment(p.from, p.to, "tunnel");
  const Vector2d d = (p.to - p.from).normalized();
  const Vector2d n(-d.y(), d.x());
  const double len = (p.to - p.from).norm();
  const double yaw = Yaw(d);
  const Vector2d mid = 0.5 * (p.from + p.to);
  const double z0 = GroundHeight(ground, mid);
  if (p.round) {
    const double r = 0.5 * p.width;
    const double zc = z0 + p.height - r;
    scene->AddCylinder(Vector3d(p.from.x(), p.from.y(), zc), Vector3d(d.x(), d.y(), 0.0), r, len,
                       false, p.material);
  } else {
    for (double side : {-1.0, 1.0}) {
      const Vector2d c = mid + side * (0.5 * p.width + 0.5 * p.thickness) * n;
      scene->AddBox(Vector3d(c.x(), c.y(), z0 + 0.5 * p.height - 0.25),
                    Vector3d(len, p.thickness, p.height + 0.5), yaw, p.material);
    }
    scene->AddBox(Vector3d(mid.x(), mid.y(), z0 + p.height + 0.5 * p.thickness),
                  Vector3d(len, p.width + 2.0 * p.thickness, p.thickness), yaw, p.material);
  }
  if (p.lamp_spacing > 0.0) {
    const double top = p.round ? z0 + p.height - 0.05 : z0 + p.height;
    for (double s = 0.5 * p.lamp_spacing; s < len; s += p.lamp_spacing) {
      const Vector2d c = p.from + s * d;
      scene->AddBox(Vector3d(c.x(), c.y(), top - 0.1), Vector3d(0.6, 0.2, 0.1), yaw, p.material);
    }
  }
}

void AddBridge(const BridgeParams& p, const HeightField& ground, Scene* scene) {
  CheckSegment(p.from, p.to, "bridge");
  if (!(p.segment > 0.0) || !(p.width > 0.0)) throw SimError("bridge: width, segment > 0");
  const Vector2d d = (p.to - p.from).normalized();
  const Vector2d n(-d.y(), d.x());
  const double len = (p.to - p.from).norm();
  const int segments = std::max(1, static_cast<int>(std::ceil(len / p.segment)));
  const double seg_len = len / segments;
  const TerrainParams& terrain = ground.params().terrain;
  // The deck top follows the smooth terrain, which is where the robot's wheels are.
  for (int k = 0; k < segments; ++k) {
    const Vector2d c = p.from + (k + 0.5) * seg_len * d;
    const double top = TerrainHeight(terrain, c.x(), c.y());
    scene->AddBox(Vector3d(c.x(), c.y(), top - 0.5 * p.thickness),
                  Vector3d(seg_len + 0.01, p.width, p.thickness), Yaw(d), p.material);
  }
  for (double side : {-1.0, 1.0}) {
    PostRowParams r = p.railing;
    r.from = p.from + side * 0.5 * p.width * n;
    r.to = p.to + side * 0.5 * p.width * n;
    // Posts stand on the deck: their base is the terrain level, not the (void) mesh.
    const double z_from = TerrainHeight(terrain, r.from.x(), r.from.y());
    const double z_to = TerrainHeight(terrain, r.to.x(), r.to.y());
    const int posts = std::max(1, static_cast<int>(std::floor(len / r.spacing))) + 1;
    for (int k = 0; k < posts; ++k) {
      const double f = static_cast<double>(k) / (posts - 1);
      const Vector2d xy = r.from + f * (r.to - r.from);
      const double z = TerrainHeight(terrain, xy.x(), xy.y());
      scene->AddCylinder(Vector3d(xy.x(), xy.y(), z), Vector3d::UnitZ(), r.radius, r.height, true,
                         r.material);
    }
    if (r.rail) {
      const Vector3d a(r.from.x(), r.from.y(), z_from + r.height);
      const Vector3d b(r.to.x(), r.to.y(), z_to + r.height);
      scene->AddCylinder(a, b - a, 1.2 * r.radius, (b - a).norm(), true, r.material);
    }
  }
}

}  // namespace ealio::sim
