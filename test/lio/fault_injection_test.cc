// Faults injected into a simulated recording, each with its expected behaviour: no crash, a
// warning that names the problem and its time, the run continuing where the data allows
// (restarting if it must) with a bounded trajectory, or a clear stop that keeps every
// estimate made before it.
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "lio/odometry.h"
#include "sim_fixture.h"

namespace ealio::lio {
namespace {

// The messages of a recording in arrival order; a fault may change stamps and contents,
// never the order they arrive in.
struct ArrivingScan {
  double arrival = 0.0;  // when the scan reaches the odometry: its true end time
  LidarScan scan;
};

struct Recording {
  std::vector<ImuSample> imu;
  std::vector<ArrivingScan> scans;
};

// The demo scene, 20 s: 2 s still, then driving; faults start at 8 s of data.
const testing::SimSequence& FaultSequence() {
  static const testing::SimSequence seq = [] {
    sim::SequenceSpec spec;
    spec.name = "lio_fault";
    spec.scene = "demo";
    spec.duration = 20.0;
    spec.seed = 12;
    return testing::CachedSequence(spec, "lio_fault_demo");
  }();
  return seq;
}

const Recording& CleanRecording() {
  static const Recording rec = [] {
    Recording r;
    io::BagReader reader(FaultSequence().output.bag, testing::SimConfig().input);
    io::BagMessage msg;
    while (reader.Next(&msg)) {
      if (msg.kind == io::BagMessageKind::kImu) r.imu.push_back(msg.imu);
      if (msg.kind == io::BagMessageKind::kLidar) r.scans.push_back({msg.scan.time_end, msg.scan});
    }
    return r;
  }();
  return rec;
}

double T0() { return CleanRecording().imu.front().time; }

struct Outcome {
  std::vector<Estimate> estimates;
  std::vector<std::string> warnings;
  std::string error;  // what Odometry threw, empty if the run completed
  int resets = 0;
};

// Feeds `rec` in arrival order: each scan once the IMU has passed its original end time.
Outcome Replay(const Recording& rec, const Config& config) {
  Outcome out;
  Odometry odometry(config.odometry);
  auto collect = [&] {
    for (std::string& w : odometry.TakeWarnings()) out.warnings.push_back(std::move(w));
  };
  try {
    size_t s = 0;
    for (const ImuSample& sample : rec.imu) {
      while (s < rec.scans.size() && rec.scans[s].arrival <= sample.time) {
        odometry.AddScan(rec.scans[s++].scan);
        collect();
      }
      odometry.AddImu(sample);
      collect();
    }
  } catch (const OdometryError& e) {
    out.error = e.what();
  }
  out.estimates = odometry.Poll();
  for (const Estimate& e : out.estimates) {
    for (const std::string& w : e.warnings) out.warnings.push_back(w);
    out.resets += e.reset != DivergenceReason::kNone;
  }
  return out;
}

double ApeMax(const std::vector<Estimate>& estimates) {
  eval::EvalParams params;
  params.align = eval::AlignMode::kOrigin;
  params.compute_rpe = false;
  return eval::Evaluate(testing::Trajectory(estimates), FaultSequence().ground_truth, params)
      .ape.trans.max;
}

bool Warned(const Outcome& out, const std::string& what) {
  for (const std::string& w : out.warnings) {
    if (w.find(what) != std::string::npos && w.find("t=") == 0) return true;
  }
  return false;
}

// Scans outside [t0 + from, t0 + to) kept; the same for IMU samples.
template <class T, class Time>
void Erase(std::vector<T>* v, double from, double to, Time time) {
  std::vector<T> kept;
  for (const T& x : *v) {
    const double t = time(x) - T0();
    if (t < from || t >= to) kept.push_back(x);
  }
  *v = kept;
}

LidarScan* ScanAt(Recording* rec, double t) {
  for (ArrivingScan& s : rec->scans) {
    if (s.arrival - T0() >= t) return &s.scan;
  }
  return &rec->scans.back().scan;
}

double ImuTime(const ImuSample& s) { return s.time; }
double ScanTime(const ArrivingScan& s) { return s.arrival; }

struct Fault {
  const char* name;
  std::function<void(Recording*, Config*)> inject;
  const char* warning;  // expected in a warning that starts with the time ("t=...")
  double max_ape;       // m, bound on the trajectory
  int min_resets = 0;
  int max_resets = 0;
};

void PrintTo(const Fault& f, std::ostream* os) { *os << f.name; }

std::vector<Fault> Faults() {
  return {
      {"imu_gap_0_5s", [](Recording* r, Config*) { Erase(&r->imu, 8.0, 8.5, ImuTime); },
       "IMU gap of", 0.1},
      {"imu_gap_5s", [](Recording* r, Config*) { Erase(&r->imu, 8.0, 13.0, ImuTime); },
       "divergence guard: IMU gap", 3.0, 1, 1},
      {"duplicated_imu_stamp",
       [](Recording* r, Config*) {
         auto it = r->imu.begin() + r->imu.size() / 2;
         r->imu.insert(it, *it);
       },
       "IMU time did not increase", 0.1},
      {"backwards_scan_stamp",
       [](Recording* r, Config*) {
         LidarScan* s = ScanAt(r, 9.0);
         s->time_end -= 0.5;
         s->time_begin -= 0.5;
       },
       "scan time did not increase", 0.1},
      {"imu_saturation",
       [](Recording* r, Config* c) {
         // A 1.05 g accelerometer range: gravity plus the vibration clip on z all along.
         c->odometry.imu_acc_range = 1.05 * 9.80665;
         for (ImuSample& s : r->imu) {
           s.acc = s.acc.cwiseMax(-c->odometry.imu_acc_range).cwiseMin(c->odometry.imu_acc_range);
         }
       },
       "saturated", 0.1},
      {"empty_scan", [](Recording* r, Config*) { ScanAt(r, 9.0)->points.clear(); },
       "scan has 0 points", 0.1},
      {"one_point_scan", [](Recording* r, Config*) { ScanAt(r, 9.0)->points.resize(1); },
       "scan has 1 points", 0.1},
      {"all_nan_scan",
       [](Recording* r, Config*) {
         for (LidarPoint& p : ScanAt(r, 9.0)->points) {
           p.p_lidar.setConstant(std::numeric_limits<float>::quiet_NaN());
         }
       },
       "non-finite points dropped", 0.1},
      {"ten_times_the_points",
       [](Recording* r, Config*) {
         LidarScan* s = ScanAt(r, 9.0);
         const std::vector<LidarPoint> original = s->points;
         for (int k = 1; k < 10; ++k) {
           for (LidarPoint p : original) {
             p.p_lidar += Eigen::Vector3f(0.003f * k, -0.002f * k, 0.001f * k);
             s->points.push_back(p);
           }
         }
       },
       nullptr, 0.1},
      {"acceleration_spike",
       [](Recording* r, Config*) {
         // A knock the IMU records and the motion does not have: 8 g along x for 50 ms is
         // 4 m/s of false velocity, which the LiDAR must correct or the guard catch.
         for (ImuSample& s : r->imu) {
           if (s.time - T0() >= 9.0 && s.time - T0() < 9.05) s.acc.x() += 8 * 9.80665;
         }
       },
       nullptr, 3.0, 0, 2},
      // 1.5 s of empty scans: the guard restarts with a fresh map, which the scans rebuild
      // once their points return (empty scans must not use up the map's bootstrap).
      {"lidar_lost_then_back",
       [](Recording* r, Config*) {
         for (ArrivingScan& a : r->scans) {
           if (a.arrival - T0() >= 9.0 && a.arrival - T0() < 10.5) a.scan.points.clear();
         }
       },
       "scans without LiDAR correspondences", 0.5, 1, 1},
      {"lidar_dropout_3s", [](Recording* r, Config*) { Erase(&r->scans, 8.0, 11.0, ScanTime); },
       "no LiDAR data for", 0.1},
      // Stamps 3 s early from 9 s on: the scans that now overlap are dropped with a warning;
      // the later ones are used at the wrong time, which no timing check can tell from a
      // late delivery, so the trajectory degrades but stays bounded.
      {"lidar_clock_jumps_back",
       [](Recording* r, Config*) {
         for (ArrivingScan& a : r->scans) {
           LidarScan& s = a.scan;
           if (a.arrival - T0() < 9.0) continue;
           s.time_end -= 3.0;
           s.time_begin -= 3.0;
           for (LidarPoint& p : s.points) p.time -= 3.0;
         }
       },
       "scan time did not increase", 20.0, 0, 3},
  };
}

class FaultInjection : public ::testing::TestWithParam<Fault> {};

TEST_P(FaultInjection, WarnsAndStaysBounded) {
  const Fault& fault = GetParam();
  Recording rec = CleanRecording();
  Config config = testing::SimConfig();
  fault.inject(&rec, &config);
  const Outcome out = Replay(rec, config);
  EXPECT_EQ(out.error, "");
  if (fault.warning) {
    EXPECT_TRUE(Warned(out, fault.warning)) << "expected: " << fault.warning;
  }
  // The run goes on to the end of the data.
  ASSERT_FALSE(out.estimates.empty());
  EXPECT_GT(out.estimates.back().time, rec.scans.back().scan.time_end - 1.0);
  const double ape_max = ApeMax(out.estimates);
  EXPECT_LT(ape_max, fault.max_ape);
  std::cout << fault.name << ": APE max " << ape_max << " m, " << out.resets << " restarts, "
            << out.warnings.size() << " warnings\n";
  EXPECT_GE(out.resets, fault.min_resets);
  EXPECT_LE(out.resets, fault.max_resets);
  for (const Estimate& e : out.estimates) {
    ASSERT_TRUE(e.state.p_world_imu.allFinite());
    EXPECT_NEAR(e.state.q_world_imu.norm(), 1.0, 1e-9);
  }
  if (HasFailure()) {
    for (const std::string& w : out.warnings) std::cerr << "warning: " << w << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultInjection, ::testing::ValuesIn(Faults()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(FaultInjection, CleanRecordingHasNoWarningsOrResets) {
  const Outcome out = Replay(CleanRecording(), testing::SimConfig());
  EXPECT_EQ(out.error, "");
  EXPECT_EQ(out.resets, 0);
  for (const std::string& w : out.warnings) ADD_FAILURE() << w;
  EXPECT_LT(ApeMax(out.estimates), 0.1);
}

// After a LiDAR-lost restart the LiDAR is used again: the map is rebuilt and the scans
// after it are registered, not IMU-only to the end.
TEST(FaultInjection, LidarIsUsedAgainAfterALidarLostRestart) {
  Recording rec = CleanRecording();
  for (ArrivingScan& a : rec.scans) {
    if (a.arrival - T0() >= 9.0 && a.arrival - T0() < 10.5) a.scan.points.clear();
  }
  const Outcome out = Replay(rec, testing::SimConfig());
  ASSERT_EQ(out.resets, 1);
  int used_after = 0, late = 0;
  for (const Estimate& e : out.estimates) {
    if (e.time - T0() < 12.0) continue;
    ++late;
    used_after += e.lidar_used && e.map_voxels > 0;
  }
  ASSERT_GT(late, 50);
  EXPECT_GT(used_after, late - 2);
}

// The recording paused for 10 minutes at 8 s (every stamp after it later by 600 s): the
// restart carries the velocity across at most 10 s of the pause, not 600 s (at about 1 m/s,
// a jump of 600 m).
TEST(FaultInjection, APausedRecordingDoesNotExtrapolateAcrossThePause) {
  Recording rec = CleanRecording();
  constexpr double kPause = 600.0;
  for (ImuSample& s : rec.imu) {
    if (s.time - T0() >= 8.0) s.time += kPause;
  }
  for (ArrivingScan& a : rec.scans) {
    if (a.arrival - T0() < 8.0) continue;
    a.arrival += kPause;
    a.scan.time_end += kPause;
    a.scan.time_begin += kPause;
    for (LidarPoint& p : a.scan.points) p.time += kPause;
  }
  const Outcome out = Replay(rec, testing::SimConfig());
  EXPECT_EQ(out.error, "");
  ASSERT_GE(out.resets, 1);
  const Estimate* before = nullptr;
  const Estimate* after = nullptr;
  for (const Estimate& e : out.estimates) {
    if (e.time - T0() < 8.0) before = &e;
    if (!after && e.time - T0() > 8.0 + kPause) after = &e;
  }
  ASSERT_TRUE(before && after);
  const double jump = (after->state.p_world_imu - before->state.p_world_imu).norm();
  EXPECT_LT(jump, 10.0 * before->state.v_world.norm() + 1.0) << "jump " << jump << " m";
}

// LiDAR stamps 10 s ahead of the IMU from 8 s on: no scan can be matched, and the odometry
// stops with a message rather than guessing, keeping the estimates made before.
TEST(FaultInjection, LidarClockJumpAheadStopsWithAClearError) {
  Recording rec = CleanRecording();
  for (ArrivingScan& a : rec.scans) {
    LidarScan& s = a.scan;
    if (a.arrival - T0() < 8.0) continue;
    s.time_end += 10.0;
    s.time_begin += 10.0;
    for (LidarPoint& p : s.points) p.time += 10.0;
  }
  const Outcome out = Replay(rec, testing::SimConfig());
  EXPECT_NE(out.error.find("clocks disagree"), std::string::npos) << out.error;
  EXPECT_TRUE(Warned(out, "clocks disagree"));
  ASSERT_GT(out.estimates.size(), 40u);
  EXPECT_LT(out.estimates.back().time - T0(), 8.1);
  EXPECT_LT(ApeMax(out.estimates), 0.1);
}

// Acceleration recorded in g read as m/s^2: the static start is 1/9.8 of gravity, which
// the initialisation refuses with a message naming the unit setting.
TEST(FaultInjection, AccelerationInGWithAConfigInMetresIsAnError) {
  Recording rec = CleanRecording();
  for (ImuSample& s : rec.imu) s.acc /= 9.80665;
  Odometry odometry(testing::SimConfig().odometry);
  try {
    for (const ImuSample& s : rec.imu) odometry.AddImu(s);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("acceleration unit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ealio::lio
