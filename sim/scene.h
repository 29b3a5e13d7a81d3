// A scene: the ground height field plus solid primitives (boxes, cylinders) and vegetation
// scatterers (small spheres that return a ray only with a probability), all in one bounding
// volume hierarchy. Anything a ray does not meet (sky, water over a ground void) returns
// nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/bvh.h"
#include "sim/height_field.h"
#include "sim/primitives.h"

namespace ealio::sim {

// Surface optics of a primitive.
struct Material {
  double reflectivity = 0.3;  // diffuse reflectivity in (0, 1]
  double return_prob = 1.0;   // probability that a ray meeting the surface returns from it
};

enum class PrimitiveType : std::uint8_t { kBox, kCylinder, kSphere };

struct Primitive {
  PrimitiveType type = PrimitiveType::kBox;
  bool capped = true;                           // cylinders
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // box/sphere centre, cylinder base
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // box half extents, cylinder unit axis
  double radius = 0.0;                          // cylinder, sphere
  double length = 0.0;                          // cylinder
  double cos_yaw = 1.0, sin_yaw = 0.0;          // box
  float reflectivity = 0.3f;
  float return_prob = 1.0f;
};

// What a cast ray found.
struct RayHit {
  double range = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // faces the ray
  double reflectivity = 0.0;
  std::int64_t primitive = -1;  // index into primitives(), -1 for the ground
};

// The axis-aligned bounds of a primitive, as the scene's hierarchy holds it (also the culling
// box of sim/surface_distance.h, so that nothing of a surface lies outside it).
Aabb BoundsOf(const Primitive& p);

class Scene {
 public:
  Scene() = default;

  void SetGround(HeightField ground, const Material& material);
  void AddBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw,
              const Material& material);
  void AddCylinder(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double radius,
                   double length, bool capped, const Material& material);
  void AddSphere(const Eigen::Vector3d& center, double radius, const Material& material);
  // Builds the hierarchy; call after the last Add and before Cast.
  void Build();

  // The nearest return of a ray with origin/unit direction within (t_min, t_max). A
  // scatterer met with probability return_prob < 1 lets the ray through or not by a hash of
  // (ray_key, primitive), so the result does not depend on traversal order and a ray with
  // the same key always behaves the same.
  bool Cast(const Ray& ray, double t_min, double t_max, std::uint64_t ray_key, RayHit* hit) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const HeightField& ground() const { return ground_; }
  std::string name;

 private:
  bool IntersectPrimitive(const Ray& ray, std::uint32_t index, double t_min, double t_max,
                          std::uint64_t ray_key, SurfaceHit* hit) const;
  void Add(const Primitive& p);

  HeightField ground_;
  double ground_reflectivity_ = 0.2;
  std::vector<Primitive> primitives_;
  std::vector<Aabb> bounds_;
  Bvh bvh_;
  bool built_ = false;
};

}  // namespace ealio::sim
