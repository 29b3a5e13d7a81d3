// The simulated rigs and the shipped configs belong together: every pair of a rig that a
// config claims (sim::ShippedPairs) has that config's topics, units, LiDAR extrinsic and
// ground-truth frame, and a short sequence of each rig tracks with its config unchanged.
#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/evaluate.h"
#include "sim/lidar_model.h"
#include "sim/sequence.h"
#include "sim_fixture.h"

namespace ealio::lio {
namespace {

const char* const kSensors[] = {"avia", "mid360", "vlp16", "avia+vlp16"};

Config LoadShippedConfig(const std::string& relative) {
  return LoadConfig(std::string(EALIO_SOURCE_DIR) + "/" + relative);
}

void ExpectSameTransform(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                         const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6) << what;
  EXPECT_LT(so3::Log(Eigen::Matrix3d(a.linear().transpose() * b.linear())).norm(), 1e-6) << what;
}

TEST(ShippedRigs, ConfigsHoldTheRigsCalibration) {
  for (const char* sensor : kSensors) {
    const sim::Rig rig = sim::MakeRig(sensor);
    const std::vector<sim::ShippedPair> pairs = sim::ShippedPairs(rig);
    EXPECT_FALSE(pairs.empty()) << sensor << ": no shipped config runs this rig";
    for (const sim::ShippedPair& p : pairs) {
      const sim::LidarMount& lidar = rig.lidars[p.lidar];
      const sim::ImuMount& imu = rig.imus[p.imu];
      const std::string what = std::string(sensor) + ", " + p.config;
      const Config config = LoadShippedConfig(p.config);
      EXPECT_EQ(config.input.lidar_topic, lidar.topic) << what;
      EXPECT_EQ(config.input.imu_topic, imu.topic) << what;
      // The simulator writes acc * acc_scale; the config multiplies it back.
      EXPECT_NEAR(config.input.imu_acc_scale * imu.model.acc_scale, 1.0, 1e-9) << what;
      ExpectSameTransform(config.odometry.T_imu_lidar,
                          imu.T_body_imu.inverse() * lidar.T_body_lidar, what + ": imu_lidar");
      EXPECT_TRUE(config.has_imu_gt) << what;
      ExpectSameTransform(config.T_imu_gt, imu.T_body_imu.inverse() * rig.T_body_gt,
                          what + ": imu_gt");
    }
  }
}

struct RigCase {
  const char* sensor;
  const char* config;
  double max_rmse;  // m
};

void PrintTo(const RigCase& c, std::ostream* os) { *os << c.sensor << " with " << c.config; }

class ShippedRigTracks : public ::testing::TestWithParam<RigCase> {};

// The demo scene, 7 s, through the rig, run with its shipped config unchanged and compared in
// the config's ground-truth frame with origin alignment (the suite's evaluation). The bounds
// are about twice what each pair measures (0.008-0.032 m; the VLP-16 on its Xsens 0.092 m:
// its rings on the trees' crowns pull the registration, docs/results.md).
TEST_P(ShippedRigTracks, WithItsShippedConfigUnchanged) {
  const RigCase c = GetParam();
  sim::SequenceSpec spec;
  spec.name = "rig_test";
  spec.scene = "demo";
  spec.sensor = c.sensor;
  spec.duration = 7.0;
  spec.seed = 11;
  std::string dir = std::string("rig_") + c.sensor;
  for (char& ch : dir) ch = ch == '+' ? '_' : ch;
  const testing::SimSequence seq = testing::CachedSequence(spec, dir);
  const Config config = LoadShippedConfig(c.config);
  const std::vector<Estimate> estimates = testing::RunOdometry(seq.output.bag, config);
  ASSERT_GE(estimates.size(), 50u);
  eval::EvalParams params;
  params.align = eval::AlignMode::kOrigin;
  params.compute_rpe = false;
  params.T_est_ref = config.T_imu_gt;
  const eval::EvalResult result =
      eval::Evaluate(testing::Trajectory(estimates), seq.ground_truth, params);
  RecordProperty("ape_rmse_m", std::to_string(result.ape.trans.rmse));
  EXPECT_LT(result.ape.trans.rmse, c.max_rmse) << c.sensor << " with " << c.config;
  EXPECT_LT(result.ape.rot_deg.rmse, 0.5) << c.sensor << " with " << c.config;
}

INSTANTIATE_TEST_SUITE_P(
    EveryRig, ShippedRigTracks,
    ::testing::Values(RigCase{"avia", "config/sim_avia.yaml", 0.05},
                      RigCase{"mid360", "config/mid360.yaml", 0.03},
                      RigCase{"vlp16", "config/botanic_garden_vlp16.yaml", 0.18},
                      RigCase{"avia+vlp16", "config/botanic_garden_avia.yaml", 0.05},
                      RigCase{"avia+vlp16", "config/botanic_garden_vlp16.yaml", 0.07}),
    [](const auto& info) {
      std::string name = std::string(info.param.sensor) + "_" + std::to_string(info.index);
      for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      return name;
    });

// The VLP-16's config drops the returns rough along their rings (preprocess.max_line_jitter:
// the demo's trees' crowns); without the key every return within range is kept.
TEST(ShippedRigs, TheVlp16ConfigDropsReturnsRoughAlongTheRings) {
  sim::SequenceSpec spec;
  spec.name = "rig_test";
  spec.scene = "demo";
  spec.sensor = "vlp16";
  spec.duration = 7.0;
  spec.seed = 11;
  const testing::SimSequence seq = testing::CachedSequence(spec, "rig_vlp16");
  Config config = LoadShippedConfig("config/botanic_garden_vlp16.yaml");
  ASSERT_GT(config.odometry.preprocess.max_line_jitter, 0.0);
  const auto kept_share = [&seq](const Config& c) {
    double raw = 0.0, kept = 0.0;
    for (const Estimate& e : testing::RunOdometry(seq.output.bag, c)) {
      raw += e.points_raw;
      kept += e.points_filtered;
    }
    return kept / raw;
  };
  const double with_filter = kept_share(config);
  config.odometry.preprocess.max_line_jitter = 0.0;
  const double without = kept_share(config);
  EXPECT_LT(with_filter, without - 0.02);  // 4 % of the demo's returns
  EXPECT_GT(with_filter, 0.3);             // the ground, the trunks and the walls stay
}

// The Avia's and the VLP-16's configs correct their plane fits for the LiDAR's range noise:
// the figure the simulator draws that sensor's noise with, the datasheet's
// (correspondence.range_sigma). The Mid-360's does not (measured to lose there).
TEST(ShippedRigs, TheAviaAndVlp16ConfigsCorrectForTheirLidarsRangeNoise) {
  const std::vector<std::pair<const char*, const char*>> configs = {
      {"config/sim_avia.yaml", "avia"},
      {"config/avia.yaml", "avia"},
      {"config/botanic_garden_avia.yaml", "avia"},
      {"config/velodyne.yaml", "vlp16"},
      {"config/botanic_garden_vlp16.yaml", "vlp16"}};
  for (const auto& [file, lidar] : configs) {
    const Config config = LoadShippedConfig(file);
    EXPECT_EQ(config.odometry.correspondence.range_sigma, sim::LidarPresetByName(lidar).range_sigma)
        << file;
    EXPECT_TRUE(MapParams(config.odometry).keep_beams) << file;
  }
  const Config mid360 = LoadShippedConfig("config/mid360.yaml");
  EXPECT_EQ(mid360.odometry.correspondence.range_sigma, 0.0);
  EXPECT_FALSE(MapParams(mid360.odometry).keep_beams);
}

}  // namespace
}  // namespace ealio::lio
