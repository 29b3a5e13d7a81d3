// Reads a scene description (config/scenes/NAME.yaml) into a built Scene plus the terrain
// and the named trajectories the scene offers. The keys are documented in
// config/scenes/README.md; an unknown key or a wrong type throws SimError naming the file
// and the key.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "sim/scene.h"
#include "sim/trajectory.h"

namespace ealio::sim {

struct SceneSpec {
  std::string name;
  std::string file;
  std::string description;
  std::uint64_t seed = 0;        // layout seed: roughness, vegetation placement
  std::shared_ptr<Scene> scene;  // built, ready to cast
  TerrainParams terrain;
  std::map<std::string, TrajectoryParams> trajectories;
};

SceneSpec LoadSceneFile(const std::string& file);

// The directory holding scenes/ and suites/: io::ShippedConfigDir().
std::string DefaultConfigDir();
// A scene name ("garden") resolves to <config_dir>/scenes/garden.yaml; a path ending in
// .yaml is taken as is. Throws SimError if the file does not exist (listing known scenes).
std::string ResolveSceneFile(const std::string& name_or_path, const std::string& config_dir);

}  // namespace ealio::sim
