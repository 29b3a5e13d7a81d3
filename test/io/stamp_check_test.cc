// One bad stamp costs one message: points timed far from their scan, and messages whose
// stamp leaves their topic's clock, are dropped alone; a real clock jump is followed.
#include "io/stamp_check.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::MakeImu;
using testing::MakeScan;
using testing::TempPath;

constexpr double kT0 = 1600000000.0;

TEST(StampCheck, APointWithAFlippedTimeBitIsDroppedFromItsScan) {
  LidarScan scan = MakeScan(kT0, 100);
  const double end = scan.time_end;
  scan.points[40].time += std::ldexp(1.0, 31) * 1e-9;  // bit 31 of a ns offset: +2.1 s
  scan.time_end = scan.points[40].time;
  EXPECT_EQ(DropPointTimeOutliers(&scan), 1u);
  EXPECT_EQ(scan.points.size(), 99u);
  EXPECT_EQ(scan.time_end, end);
  EXPECT_EQ(scan.time_begin, kT0);
}

TEST(StampCheck, TenPercentOfPointsTimedLateAreDropped) {
  LidarScan scan = MakeScan(kT0, 100);
  const double end = scan.time_end;
  for (int i = 0; i < 100; i += 10) scan.points[i].time += 3.0;
  scan.time_end += 3.0;
  EXPECT_EQ(DropPointTimeOutliers(&scan), 10u);
  EXPECT_LE(scan.time_end, end);
}

TEST(StampCheck, ASoundScanIsLeftExactlyAsItIs) {
  LidarScan scan = MakeScan(kT0, 100);
  const LidarScan before = scan;
  EXPECT_EQ(DropPointTimeOutliers(&scan), 0u);
  EXPECT_EQ(scan.time_begin, before.time_begin);
  EXPECT_EQ(scan.time_end, before.time_end);
  EXPECT_EQ(scan.points.size(), before.points.size());
}

TEST(StampCheck, GateDropsAnOutlierAloneAndFollowsARealJump) {
  StampGate gate;
  using V = StampGate::Verdict;
  double t = kT0;
  for (int i = 0; i < 10; ++i, t += 0.1) EXPECT_EQ(gate.Judge("/a", t + 0.01, t), V::kAccept);
  EXPECT_EQ(gate.Judge("/a", t + 1000.0, t), V::kDrop);  // one stamp in the far future
  EXPECT_NEAR(gate.last_jump(), 1000.0 - 0.01, 1e-6);
  t += 0.1;
  EXPECT_EQ(gate.Judge("/a", t - 500.0, t), V::kDrop);  // one in the far past
  t += 0.1;
  for (int i = 0; i < 10; ++i, t += 0.1) EXPECT_EQ(gate.Judge("/a", t + 0.01, t), V::kAccept);
  // Another topic has its own clock.
  EXPECT_EQ(gate.Judge("/b", t - 3600.0, t), V::kAccept);
  // The clock of /a jumps by 10 s for good: four dropped, then followed.
  for (int i = 0; i < 4; ++i, t += 0.1) EXPECT_EQ(gate.Judge("/a", t + 10.0, t), V::kDrop);
  EXPECT_EQ(gate.Judge("/a", t + 10.0, t), V::kClockJumped);
  t += 0.1;
  EXPECT_EQ(gate.Judge("/a", t + 10.0, t), V::kAccept);
}

// A clock that jumps by a day and stays there (its sync lost) is not followed: bridging a
// day would extrapolate the motion over it. The verdict says so once the jump is confirmed.
TEST(StampCheck, GateRefusesToFollowAJumpOfADay) {
  StampGate gate;
  using V = StampGate::Verdict;
  double t = kT0;
  for (int i = 0; i < 10; ++i, t += 0.1) EXPECT_EQ(gate.Judge("/a", t, t), V::kAccept);
  for (int i = 0; i < 4; ++i, t += 0.1) EXPECT_EQ(gate.Judge("/a", t + 86400.0, t), V::kDrop);
  EXPECT_EQ(gate.Judge("/a", t + 86400.0, t), V::kClockBroken);
}

// In a bag: one scan stamped 1000 s ahead and one IMU sample 500 s ahead, each recorded at
// its true time; both are dropped with a warning naming topic and stamp, nothing else is.
TEST(StampCheck, ReaderDropsOneOutlierStampPerTopicAndNothingElse) {
  const std::string path = TempPath("outliers.bag");
  constexpr int kImu = 400, kScans = 20;
  {
    BagWriter w(path);
    for (int i = 0; i < kImu; ++i) {
      ImuSample s = MakeImu(kT0 + 0.005 * i, i);
      if (i == 150) {
        w.RecordNextAt(s.time);
        s.time += 500.0;
      }
      w.WriteImu("/livox/imu", s, "imu");
      if (i % 20 == 19) {
        LidarScan scan = MakeScan(kT0 + 0.005 * i, 100);
        if (i == 99) {
          w.RecordNextAt(scan.time_end);
          for (LidarPoint& p : scan.points) p.time += 1000.0;
          scan.time_begin += 1000.0;
          scan.time_end += 1000.0;
        }
        w.WriteLivox("/livox/lidar", scan, "livox");
      }
    }
  }
  const BagReaderParams params;
  BagReader reader(path, params);
  BagMessage msg;
  int imu = 0, scans = 0;
  while (reader.Next(&msg)) {
    imu += msg.kind == BagMessageKind::kImu;
    scans += msg.kind == BagMessageKind::kLidar;
  }
  EXPECT_EQ(imu, kImu - 1);
  EXPECT_EQ(scans, kScans - 1);
  EXPECT_EQ(reader.stats().stamps_dropped, 2u);
  ASSERT_EQ(reader.warnings().size(), 2u);
  for (const std::string& w : reader.warnings()) {
    EXPECT_NE(w.find("off the topic's clock"), std::string::npos) << w;
    EXPECT_NE(w.find("dropped"), std::string::npos) << w;
  }
  EXPECT_NE(reader.warnings()[0].find("topic /livox/lidar at t="), std::string::npos)
      << reader.warnings()[0];
  EXPECT_NE(reader.warnings()[1].find("topic /livox/imu at t=1600000000.75"), std::string::npos)
      << reader.warnings()[1];
}

// In a bag, a day's jump of the IMU's stamps stops the reader with an error that says so,
// after every message before it (ealio_run exits 1 instead of a trajectory 60 km away).
TEST(StampCheck, ReaderStopsAtAClockJumpOfADay) {
  const std::string path = TempPath("day.bag");
  {
    BagWriter w(path);
    for (int i = 0; i < 400; ++i) {
      ImuSample s = MakeImu(kT0 + 0.005 * i, i);
      if (i >= 200) {
        w.RecordNextAt(s.time);
        s.time += 86400.0;
      }
      w.WriteImu("/livox/imu", s, "imu");
    }
  }
  BagReaderParams params;
  params.lidar_topic.clear();
  const testing::Outcome o = testing::ReadAll(path, params);
  EXPECT_TRUE(o.threw);
  EXPECT_EQ(o.code, IoErrorCode::kCorrupt);
  EXPECT_NE(o.what.find("more than an hour"), std::string::npos) << o.what;
  EXPECT_EQ(o.messages, 200);
}

}  // namespace
}  // namespace ealio::io
