// The study suite (config/suites/degeneracy.yaml): every sequence names a scene and a
// trajectory that exist, its stretches lie within it, its tunnel and blank-wall stretches
// are where the platform is inside a tunnel or sees no pillar, and its stop stretch is when
// the trajectory rests; a stretch the suite cannot hold is an error naming file and key. The
// seeds suite repeats their sequences with other noise seeds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/constants.h"
#include "sim/scene_loader.h"
#include "sim/suite.h"
#include "sim/trajectory.h"
#include "sim/yaml_reader.h"

namespace ealio::sim {
namespace {

std::string ConfigDir() { return std::string(EALIO_SOURCE_DIR) + "/config"; }

double TotalDuration(const Suite& suite) {
  double total = 0.0;
  for (const SequenceSpec& s : suite.sequences) total += s.duration;
  return total;
}

// Whether (x, y) is inside one of the scene file's tunnels (between its portals, within
// its width).
bool InsideTunnel(const std::string& scene_file, const Eigen::Vector2d& xy) {
  const YamlReader root = YamlReader::Load(scene_file);
  if (!root.Has("tunnels")) return false;
  const YamlReader tunnels = root["tunnels"];
  for (size_t i = 0; i < tunnels.size(); ++i) {
    const YamlReader t = tunnels[i];
    const Eigen::Vector2d a = t.Vec2("from"), b = t.Vec2("to");
    const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
    const double along = (xy - a).dot(d), across = std::abs((xy - a).dot(n));
    if (along > 0.0 && along < (b - a).norm() && across < 0.5 * t.Double("width")) return true;
  }
  return false;
}

// Whether a pillar of the scene file's post rows (placed as sim::AddPostRow places them) is
// inside the Avia's horizontal field of view from the body pose T.
bool PillarInView(const std::string& scene_file, const Eigen::Isometry3d& T) {
  const YamlReader root = YamlReader::Load(scene_file);
  if (!root.Has("posts")) return false;
  const Eigen::Vector2d eye = T.translation().head<2>();
  const Eigen::Vector3d forward = T.linear().col(0);
  const double heading = std::atan2(forward.y(), forward.x());
  const YamlReader rows = root["posts"];
  for (size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Vector2d a = rows[i].Vec2("from"), b = rows[i].Vec2("to");
    const double radius = rows[i].Double("radius");
    const int n =
        std::max(1, static_cast<int>(std::floor((b - a).norm() / rows[i].Double("spacing")))) + 1;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d d = a + (b - a) * (static_cast<double>(k) / (n - 1)) - eye;
      const double off = std::remainder(std::atan2(d.y(), d.x()) - heading, 2.0 * kPi);
      if (std::abs(off) - std::asin(radius / d.norm()) < DegToRad(0.5 * 70.4)) return true;
    }
  }
  return false;
}

TEST(DegeneracySuite, EverySequenceIsCompleteAndItsStretchesFit) {
  const Suite suite = LoadSuite("degeneracy", ConfigDir());
  ASSERT_GE(suite.sequences.size(), 6u);
  for (const SequenceSpec& s : suite.sequences) {
    SCOPED_TRACE(s.name);
    const SceneSpec scene = LoadSceneFile(ResolveSceneFile(s.scene, ConfigDir()));
    ASSERT_TRUE(scene.trajectories.count(s.trajectory));
    EXPECT_EQ(s.sensor, "avia");
    EXPECT_FALSE(s.why.empty());
    EXPECT_GT(s.difficulty, 0);
    EXPECT_GE(s.duration, 60.0);
    EXPECT_LE(s.duration, 150.0);
    ASSERT_TRUE(suite.stretches.count(s.name));
    for (const Stretch& st : suite.stretches.at(s.name)) {
      EXPECT_GE(st.from, 0.0);
      EXPECT_LT(st.from, st.to);
      EXPECT_LE(st.to, s.duration);
    }
  }
  // The study suite costs no more time than the default suite.
  EXPECT_LE(TotalDuration(suite), TotalDuration(LoadSuite("default", ConfigDir())));
}

// Tunnel stretches are where the ground truth is inside a tunnel, blank-wall stretches where
// no pillar is in view (both to 0.5 s); stop stretches are the trajectory's rest windows.
TEST(DegeneracySuite, TunnelAndStopStretchesMatchTheGroundTruth) {
  const Suite suite = LoadSuite("degeneracy", ConfigDir());
  int tunnels = 0, stops = 0, blank_walls = 0;
  for (const SequenceSpec& s : suite.sequences) {
    SCOPED_TRACE(s.name);
    const std::string file = ResolveSceneFile(s.scene, ConfigDir());
    const SceneSpec scene = LoadSceneFile(file);
    const Trajectory traj(scene.trajectories.at(s.trajectory), scene.terrain, 1);
    auto inside = [&](double t) {
      return InsideTunnel(file, traj.Pose(t).translation().head<2>());
    };
    for (const Stretch& st : suite.stretches.at(s.name)) {
      if (st.kind == "tunnel") {
        ++tunnels;
        EXPECT_FALSE(inside(st.from - 0.5)) << st.from;
        EXPECT_TRUE(inside(st.from + 0.5)) << st.from;
        EXPECT_TRUE(inside(0.5 * (st.from + st.to)));
        EXPECT_TRUE(inside(st.to - 0.5)) << st.to;
        if (st.to + 0.5 < s.duration) {
          EXPECT_FALSE(inside(st.to + 0.5)) << st.to;
        }
      } else if (st.kind == "blank_wall") {
        ++blank_walls;
        auto pillar = [&](double t) { return PillarInView(file, traj.Pose(t)); };
        EXPECT_TRUE(pillar(st.from - 0.5)) << st.from;
        EXPECT_FALSE(pillar(st.from + 0.5)) << st.from;
        EXPECT_FALSE(pillar(0.5 * (st.from + st.to)));
        EXPECT_FALSE(pillar(st.to - 0.5)) << st.to;
        EXPECT_TRUE(pillar(st.to + 0.5)) << st.to;
      } else if (st.kind == "stop") {
        ++stops;
        ASSERT_EQ(traj.StopWindows().size(), 1u);
        EXPECT_NEAR(st.from, traj.StopWindows()[0].rest_begin, 0.05);
        EXPECT_NEAR(st.to, traj.StopWindows()[0].rest_end, 0.05);
      }
    }
  }
  EXPECT_GE(tunnels, 3);
  EXPECT_EQ(stops, 1);
  EXPECT_EQ(blank_walls, 1);
}

// tunnel_stop and tunnel_nostop differ only by the stop: same scene, path, sensor and seed.
TEST(DegeneracySuite, StopPairDiffersOnlyByTheStop) {
  const Suite suite = LoadSuite("degeneracy", ConfigDir());
  const SequenceSpec& with = FindSequence(suite, "tunnel_stop");
  const SequenceSpec& without = FindSequence(suite, "tunnel_nostop");
  EXPECT_EQ(with.scene, without.scene);
  EXPECT_EQ(with.seed, without.seed);
  EXPECT_EQ(with.sensor, without.sensor);
  const SceneSpec scene = LoadSceneFile(ResolveSceneFile(with.scene, ConfigDir()));
  const TrajectoryParams& a = scene.trajectories.at(with.trajectory);
  const TrajectoryParams& b = scene.trajectories.at(without.trajectory);
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.cruise_speed, b.cruise_speed);
  ASSERT_EQ(a.stops.size(), 1u);
  EXPECT_EQ(a.stops[0].duration, 10.0);
  EXPECT_TRUE(b.stops.empty());
  // The stop costs its duration plus one ramp; the pair covers the same path.
  EXPECT_DOUBLE_EQ(with.duration - without.duration, a.stops[0].duration + a.accel_duration);
}

// Each entry of `name` (a suite of repeats) is its original in the default or the study suite
// but for name, seed and why; every seed is new and the stretches are the original's.
void ExpectEachEntryIsItsOriginalWithAnotherSeed(const std::string& name) {
  const Suite repeats = LoadSuite(name, ConfigDir());
  const Suite defaults = LoadSuite("default", ConfigDir());
  const Suite study = LoadSuite("degeneracy", ConfigDir());
  for (const SequenceSpec& s : repeats.sequences) {
    SCOPED_TRACE(s.name);
    const std::string original = s.name.substr(0, s.name.rfind("_s"));
    const bool in_default = std::any_of(defaults.sequences.begin(), defaults.sequences.end(),
                                        [&](const SequenceSpec& d) { return d.name == original; });
    const SequenceSpec& o = FindSequence(in_default ? defaults : study, original);
    EXPECT_EQ(s.name, original + "_s" + std::to_string(s.seed));
    EXPECT_EQ(s.scene, o.scene);
    EXPECT_EQ(s.trajectory, o.trajectory);
    EXPECT_EQ(s.sensor, o.sensor);
    EXPECT_EQ(s.duration, o.duration);
    EXPECT_EQ(s.speed, o.speed);
    EXPECT_EQ(s.style, o.style);
    EXPECT_NE(s.seed, o.seed);
    EXPECT_FALSE(s.why.empty());
    if (study.stretches.count(original)) {
      ASSERT_TRUE(repeats.stretches.count(s.name));
      EXPECT_EQ(repeats.stretches.at(s.name).size(), study.stretches.at(original).size());
    }
  }
}

// The seeds suite (config/suites/seeds.yaml) repeats sequences of the other two with other
// noise seeds.
TEST(SeedsSuite, EachEntryIsItsOriginalWithAnotherSeed) {
  ASSERT_GE(LoadSuite("seeds", ConfigDir()).sequences.size(), 9u);
  ExpectEachEntryIsItsOriginalWithAnotherSeed("seeds");
}

// The stops suite (config/suites/stops.yaml): the tunnel with and without its stop, each seed
// in both, so that every stop has its reference.
TEST(StopsSuite, EachSeedHasTheStopAndItsReference) {
  const Suite stops = LoadSuite("stops", ConfigDir());
  ASSERT_EQ(stops.sequences.size(), 6u);
  ExpectEachEntryIsItsOriginalWithAnotherSeed("stops");
  for (const int seed : {101, 102, 103}) {
    const std::string suffix = "_s" + std::to_string(seed);
    EXPECT_EQ(FindSequence(stops, "tunnel_stop" + suffix).seed, seed);
    EXPECT_EQ(FindSequence(stops, "tunnel_nostop" + suffix).seed, seed);
  }
}

TEST(DegeneracySuite, BadStretchNamesFileAndKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(EALIO_BINARY_DIR) / "test_sim_out" / "suite";
  fs::create_directories(dir);
  const std::string file = (dir / "s.yaml").string();
  auto expect_error = [&](const std::string& stretch, const std::string& needle) {
    std::ofstream(file) << "name: s\nsequences:\n  - {name: a, scene: demo, duration: 20, "
                        << "stretches: [" << stretch << "]}\n";
    try {
      LoadSuite(file, ConfigDir());
      FAIL() << "expected an error for " << stretch;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expect_error("{from: 5, to: 30, kind: tunnel}", "sequences[0].stretches[0]");
  expect_error("{from: 8, to: 5, kind: tunnel}", "sequences[0].stretches[0]");
  expect_error("{from: 1, to: 5, kind: cave}", "stretches[0].kind");
  expect_error("{from: 1, to: 5, kind: open, note: x}", "stretches[0].note");
  std::ofstream(file) << "name: s\nsequences:\n  - {name: a, scene: demo, duration: 20, "
                      << "stretches: [{from: 1, to: 5, kind: stop}]}\n";
  const Suite ok = LoadSuite(file, ConfigDir());
  ASSERT_EQ(ok.stretches.at("a").size(), 1u);
  EXPECT_EQ(ok.stretches.at("a")[0].kind, "stop");
}

}  // namespace
}  // namespace ealio::sim
