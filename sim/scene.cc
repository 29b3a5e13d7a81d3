#include "sim/scene.h"

#include <cmath>
#include <utility>

#include "sim/random.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

void CheckMaterial(const Material& m, const char* what) {
  if (!(m.reflectivity > 0.0 && m.reflectivity <= 1.0) ||
      !(m.return_prob >= 0.0 && m.return_prob <= 1.0)) {
    throw SimError(std::string(what) +
                   ": reflectivity must be in (0, 1] and return_prob in [0, 1]");
  }
}

}  // namespace

Aabb BoundsOf(const Primitive& p) {
  Aabb box;
  switch (p.type) {
    case PrimitiveType::kBox: {
      const double hx = std::abs(p.cos_yaw) * p.b.x() + std::abs(p.sin_yaw) * p.b.y();
      const double hy = std::abs(p.sin_yaw) * p.b.x() + std::abs(p.cos_yaw) * p.b.y();
      const Eigen::Vector3d h(hx, hy, p.b.z());
      box.min = p.a - h;
      box.max = p.a + h;
      break;
    }
    case PrimitiveType::kCylinder: {
      // The bounds of the two end discs: per axis, r * sqrt(1 - axis_k^2).
      const Eigen::Vector3d e =
          p.radius * (Eigen::Vector3d::Ones() - p.b.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      const Eigen::Vector3d top = p.a + p.length * p.b;
      box.min = p.a.cwiseMin(top) - e;
      box.max = p.a.cwiseMax(top) + e;
      break;
    }
    case PrimitiveType::kSphere:
      box.min = p.a - Eigen::Vector3d::Constant(p.radius);
      box.max = p.a + Eigen::Vector3d::Constant(p.radius);
      break;
  }
  return box;
}

void Scene::SetGround(HeightField ground, const Material& material) {
  CheckMaterial(material, "ground");
  ground_ = std::move(ground);
  ground_reflectivity_ = material.reflectivity;
}

void Scene::Add(const Primitive& p) {
  primitives_.push_back(p);
  built_ = false;
}

void Scene::AddBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw,
                   const Material& material) {
  CheckMaterial(material, "box");
  if (!(size.minCoeff() > 0.0)) throw SimError("box: size must be positive");
  Primitive p;
  p.type = PrimitiveType::kBox;
  p.a = center;
  p.b = 0.5 * size;
  p.cos_yaw = std::cos(yaw);
  p.sin_yaw = std::sin(yaw);
  p.reflectivity = static_cast<float>(material.reflectivity);
  p.return_prob = static_cast<float>(material.return_prob);
  Add(p);
}

void Scene::AddCylinder(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double radius,
                        double length, bool capped, const Material& material) {
  CheckMaterial(material, "cylinder");
  if (!(radius > 0.0) || !(length > 0.0) || !(axis.norm() > 0.0)) {
    throw SimError("cylinder: radius, length and axis must be non-zero");
  }
  Primitive p;
  p.type = PrimitiveType::kCylinder;
  p.capped = capped;
  p.a = base;
  p.b = axis.normalized();
  p.radius = radius;
  p.length = length;
  p.reflectivity = static_cast<float>(material.reflectivity);
  p.return_prob = static_cast<float>(material.return_prob);
  Add(p);
}

void Scene::AddSphere(const Eigen::Vector3d& center, double radius, const Material& material) {
  CheckMaterial(material, "sphere");
  if (!(radius > 0.0)) throw SimError("sphere: radius must be positive");
  Primitive p;
  p.type = PrimitiveType::kSphere;
  p.a = center;
  p.radius = radius;
  p.reflectivity = static_cast<float>(material.reflectivity);
  p.return_prob = static_cast<float>(material.return_prob);
  Add(p);
}

void Scene::Build() {
  bounds_.clear();
  bounds_.reserve(primitives_.size());
  for (const Primitive& p : primitives_) bounds_.push_back(BoundsOf(p));
  bvh_.Build(bounds_);
  built_ = true;
}

bool Scene::IntersectPrimitive(const Ray& ray, std::uint32_t index, double t_min, double t_max,
                               std::uint64_t ray_key, SurfaceHit* hit) const {
  const Primitive& p = primitives_[index];
  bool met = false;
  switch (p.type) {
    case PrimitiveType::kBox:
      met = IntersectBox(ray, p.a, p.b, p.cos_yaw, p.sin_yaw, t_min, t_max, hit);
      break;
    case PrimitiveType::kCylinder:
      met = IntersectCylinder(ray, p.a, p.b, p.radius, p.length, p.capped, t_min, t_max, hit);
      break;
    case PrimitiveType::kSphere:
      met = IntersectSphere(ray, p.a, p.radius, t_min, t_max, hit);
      break;
  }
  if (!met) return false;
  if (p.return_prob >= 1.0f) return true;
  // A leaf or twig the beam grazes: returns with probability return_prob, else the ray goes
  // on through the gaps of the foliage.
  return HashUniform(ray_key * 0x100000001b3ULL ^ index) < p.return_prob;
}

bool Scene::Cast(const Ray& ray, double t_min, double t_max, std::uint64_t ray_key,
                 RayHit* hit) const {
  if (!built_) throw SimError("Scene::Cast: call Build() after adding primitives");
  double best = t_max;
  SurfaceHit s, best_s;
  std::int64_t best_index = -1;
  bool found = false;
  bvh_.Traverse(ray.origin, ray.dir, t_min, &best, [&](std::uint32_t index, double lo, double* hi) {
    if (IntersectPrimitive(ray, index, lo, *hi, ray_key, &s)) {
      *hi = s.t;
      best_s = s;
      best_index = index;
      found = true;
    }
  });
  if (ground_.Intersect(ray, t_min, best, &s)) {
    best_s = s;
    best_index = -1;
    found = true;
  }
  if (!found) return false;
  hit->range = best_s.t;
  hit->normal = best_s.normal;
  hit->reflectivity = best_index < 0 ? ground_reflectivity_ : primitives_[best_index].reflectivity;
  hit->primitive = best_index;
  return true;
}

}  // namespace ealio::sim
