// A short simulated Avia sequence shared by the pipeline tests, generated once per process.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/types.h"
#include "io/bag_reader.h"
#include "io/trajectory.h"
#include "lio/config.h"
#include "lio/odometry.h"
#include "sim/sequence.h"

namespace ealio::lio::testing {

struct SimSequence {
  std::string dir;
  sim::SequenceOutput output;
  std::vector<StampedPose> ground_truth;
};

// A simulated sequence generated once into <build>/test_data/<dir_name> and shared by the
// test processes: each generates into its own folder and renames it into place, so parallel
// processes never see half a sequence.
inline SimSequence CachedSequence(const sim::SequenceSpec& spec, const std::string& dir_name,
                                  io::BagFormat format = io::BagFormat::kRos1) {
  namespace fs = std::filesystem;
  SimSequence s;
  s.dir = std::string(EALIO_BINARY_DIR) + "/test_data/" + dir_name;
  if (!fs::exists(s.dir + "/meta.yaml")) {
    const std::string tmp = s.dir + ".tmp" + std::to_string(::getpid());
    sim::GenerateSequence(spec, tmp, std::string(EALIO_SOURCE_DIR) + "/config", nullptr, format);
    std::error_code ec;
    fs::rename(tmp, s.dir, ec);  // fails harmlessly if another process got there first
    fs::remove_all(tmp, ec);
  }
  s.output.bag = s.dir + (format == io::BagFormat::kRos2Sqlite ? "/sequence"
                          : format == io::BagFormat::kRos2Mcap ? "/sequence.mcap"
                                                               : "/sequence.bag");
  s.output.ground_truth = s.dir + "/ground_truth.tum";
  s.ground_truth = io::ReadTum(s.output.ground_truth);
  return s;
}

// The demo scene, 7 s (2 s still, then moving), seed 11.
inline const SimSequence& ShortDemoSequence() {
  static const SimSequence seq = [] {
    sim::SequenceSpec spec;
    spec.name = "lio_test";
    spec.scene = "demo";
    spec.duration = 7.0;
    spec.seed = 11;
    return CachedSequence(spec, "lio_short_demo");
  }();
  return seq;
}

inline Config SimConfig() {
  return LoadConfig(std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml");
}

// Streams a bag's IMU samples and scans into `odometry`.
inline void FeedBag(const std::string& bag, const Config& config, Odometry* odometry) {
  io::BagReader reader(bag, config.input);
  io::BagMessage msg;
  while (reader.Next(&msg)) {
    if (msg.kind == io::BagMessageKind::kImu) odometry->AddImu(msg.imu);
    if (msg.kind == io::BagMessageKind::kLidar) odometry->AddScan(msg.scan);
  }
}

// Streams a bag through a fresh Odometry and returns every estimate.
inline std::vector<Estimate> RunOdometry(const std::string& bag, const Config& config) {
  Odometry odometry(config.odometry);
  FeedBag(bag, config, &odometry);
  return odometry.Poll();
}

inline std::vector<StampedPose> Trajectory(const std::vector<Estimate>& estimates) {
  std::vector<StampedPose> out;
  for (const Estimate& e : estimates)
    out.push_back({e.time, e.state.q_world_imu, e.state.p_world_imu});
  return out;
}

}  // namespace ealio::lio::testing
