// Every trajectory a scene offers must be one a robot could drive: near the polyline its
// author drew, and never through the scene's geometry (a path through a tunnel wall puts
// the sensor outside the tunnel, and the sequence measures nothing).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scene_loader.h"
#include "sim/trajectory.h"

namespace ealio::sim {
namespace {

double DistanceToPolyline(const std::vector<Eigen::Vector2d>& closed, const Eigen::Vector2d& p) {
  double best = 1e300;
  for (size_t k = 0; k < closed.size(); ++k) {
    const Eigen::Vector2d a = closed[k], d = closed[(k + 1) % closed.size()] - a;
    const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * d - p).norm());
  }
  return best;
}

std::vector<std::string> SceneFiles() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(DefaultConfigDir() + "/scenes")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class ScenePaths : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenePaths, StayNearTheirWaypointsAndClearOfGeometry) {
  const SceneSpec spec = LoadSceneFile(GetParam());
  for (const auto& [name, params] : spec.trajectories) {
    SCOPED_TRACE(spec.name + "/" + name);
    const Trajectory trajectory(params, spec.terrain, 1);
    double worst_deviation = 0.0;
    int collisions = 0;
    Eigen::Vector3d previous = trajectory.Pose(0.0).translation();
    for (double t = 0.05; trajectory.Distance(t) < trajectory.path_length(); t += 0.05) {
      const Eigen::Vector3d p = trajectory.Pose(t).translation();
      worst_deviation =
          std::max(worst_deviation, DistanceToPolyline(params.waypoints, p.head<2>()));
      const Eigen::Vector3d step = p - previous;
      if (step.norm() > 1e-9) {
        Ray ray;
        ray.origin = previous;
        ray.dir = step.normalized();
        RayHit hit;
        if (spec.scene->Cast(ray, 0.0, step.norm(), 0, &hit)) ++collisions;
      }
      previous = p;
    }
    EXPECT_LT(worst_deviation, 1.5);
    EXPECT_EQ(collisions, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(AllScenes, ScenePaths, ::testing::ValuesIn(SceneFiles()),
                         [](const auto& info) {
                           return std::filesystem::path(info.param).stem().string();
                         });

}  // namespace
}  // namespace ealio::sim
