// Builders that expand the compound objects of a scene description into primitives: walls,
// rows of posts with a rail, trees (trunk + canopy scatterers), bushes, tunnels and
// bridges. Heights are given above the ground mesh at the object's position, so a scene
// file need not know the terrain.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/height_field.h"
#include "sim/random.h"
#include "sim/scene.h"

namespace ealio::sim {

// Ground height under (x, y): the mesh, or the smooth terrain over a void.
double GroundHeight(const HeightField& ground, const Eigen::Vector2d& xy);

struct WallParams {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::UnitX();
  double height = 3.0, thickness = 0.3, base = 0.0;  // base: bottom above the ground
  Material material{0.5, 1.0};
};
void AddWall(const WallParams& p, const HeightField& ground, Scene* scene);

struct PostRowParams {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::UnitX();
  double spacing = 2.0, radius = 0.04, height = 1.1, base = 0.0;
  bool rail = true;  // a horizontal rail along the post tops
  Material material{0.4, 1.0};
};
void AddPostRow(const PostRowParams& p, const HeightField& ground, Scene* scene);

struct VegetationParams {
  GroundRegion region;
  int count = 10;
  double min_spacing = 2.0;                                  // m between stems
  Eigen::Vector2d trunk_radius = Eigen::Vector2d(0.1, 0.3);  // trees only; 0 for bushes
  Eigen::Vector2d height = Eigen::Vector2d(2.0, 5.0);        // trunk height / bush centre
  Eigen::Vector2d crown_radius = Eigen::Vector2d(1.5, 3.0);
  double crown_flatness = 0.7;  // vertical / horizontal semi-axis of the crown ellipsoid
  double density = 40.0;        // scatterers per m^3 of crown
  double leaf_size = 0.08;      // m, scatterer radius
  double return_prob = 0.5;     // per scatterer a ray meets
  Material trunk{0.3, 1.0};
  double leaf_reflectivity = 0.35;
  // Stems keep `clearance` (plus the crown radius for bushes) from these points: the
  // robot's paths, so that no tree grows on a trail.
  std::vector<Eigen::Vector2d> keep_out;
  double clearance = 1.5;
};
// Trees if trunk_radius.y() > 0, else bushes (crowns resting on the ground).
void AddVegetation(const VegetationParams& p, const HeightField& ground, Rng* rng, Scene* scene);

struct TunnelParams {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d(50.0, 0.0);
  double width = 5.0, height = 4.0, thickness = 0.4;
  bool round = false;         // a circular bore of diameter `width` instead of a box section
  double lamp_spacing = 0.0;  // m between small ceiling lamps; 0: none (uniform bore)
  Material material{0.3, 1.0};
};
void AddTunnel(const TunnelParams& p, const HeightField& ground, Scene* scene);

struct BridgeParams {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d(20.0, 0.0);
  double width = 3.0, thickness = 0.3;
  double segment = 1.0;   // deck built of segments this long, each level with the terrain
  PostRowParams railing;  // from/to/base are set per side
  Material material{0.3, 1.0};
};
void AddBridge(const BridgeParams& p, const HeightField& ground, Scene* scene);

}  // namespace ealio::sim
