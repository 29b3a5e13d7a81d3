#include "io/trajectory.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::TempPath;

std::vector<StampedPose> SomePoses() {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.time = 1700000000.123456789 + 0.1 * i;
    p.p = Eigen::Vector3d(1.5 * i, -2.25, 0.125 * i);
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    poses.push_back(p);
  }
  return poses;
}

void ExpectSame(const StampedPose& a, const StampedPose& b, double time_tol) {
  EXPECT_NEAR(a.time, b.time, time_tol);
  EXPECT_LT((a.p - b.p).norm(), 1e-8);
  EXPECT_LT(a.q.angularDistance(b.q), 1e-8);
}

TEST(Trajectory, TumRoundTrip) {
  const std::string path = TempPath("t.tum");
  const auto poses = SomePoses();
  WriteTum(path, poses);
  const auto back = ReadTum(path);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) ExpectSame(poses[i], back[i], 1e-6);
}

TEST(Trajectory, TumWriterFlushesEveryLine) {
  const std::string path = TempPath("s.tum");
  const auto poses = SomePoses();
  TumWriter writer(path);
  writer.Append(poses[0]);
  writer.Append(poses[1]);
  // Read while the writer is still open, as after a killed run.
  const auto back = ReadTum(path);
  ASSERT_EQ(back.size(), 2u);
  ExpectSame(poses[1], back[1], 1e-6);
}

TEST(Trajectory, TumSkipsCommentsAndBlankLines) {
  const std::string path = TempPath("c.tum");
  std::ofstream(path) << "# t x y z qx qy qz qw\n\n1 0 0 0 0 0 0 2\n";
  const auto back = ReadTum(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_DOUBLE_EQ(back[0].q.w(), 1.0);  // normalised
}

TEST(Trajectory, KittiRoundTripHasIndexTimes) {
  const std::string path = TempPath("k.txt");
  const auto poses = SomePoses();
  WriteKitti(path, poses);
  const auto back = ReadKitti(path);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].time, static_cast<double>(i));
    EXPECT_LT((poses[i].p - back[i].p).norm(), 1e-8);
    EXPECT_LT(poses[i].q.angularDistance(back[i].q), 1e-8);
  }
}

// "index time 3x4" lines (BALM's benchmark poses): the time is the second column.
TEST(Trajectory, IndexedPosesCarryTheirTimes) {
  const std::string kitti = TempPath("i.kitti");
  const auto poses = SomePoses();
  WriteKitti(kitti, poses);
  std::ifstream in(kitti);
  const std::string path = TempPath("indexed.txt");
  std::ofstream out(path);
  out << "# index stamp T_world_lidar\n";
  std::string line;
  for (size_t i = 0; std::getline(in, line); ++i) {
    char stamp[64];
    std::snprintf(stamp, sizeof(stamp), "%.6f", poses[i].time);
    out << i << " " << stamp << " " << line << "\n";
  }
  out.close();
  for (const auto& back : {ReadIndexedPoses(path), ReadPoseFile(path)}) {
    ASSERT_EQ(back.size(), poses.size());
    for (size_t i = 0; i < poses.size(); ++i) ExpectSame(back[i], poses[i], 1e-6);
  }
}

// ReadPoseFile tells the three layouts apart by the first line's width, and refuses others.
TEST(Trajectory, PoseFileLayoutIsDetectedByItsWidth) {
  const auto poses = SomePoses();
  const std::string tum = TempPath("any.tum"), kitti = TempPath("any.kitti");
  WriteTum(tum, poses);
  WriteKitti(kitti, poses);
  const auto from_tum = ReadPoseFile(tum);
  const auto from_kitti = ReadPoseFile(kitti);
  ASSERT_EQ(from_tum.size(), poses.size());
  ASSERT_EQ(from_kitti.size(), poses.size());
  ExpectSame(from_tum[3], poses[3], 1e-6);
  EXPECT_EQ(from_kitti[3].time, 3.0);
  const std::string bad = TempPath("seven.txt");
  std::ofstream(bad) << "1 2 3 4 5 6 7\n";
  EXPECT_THROW(ReadPoseFile(bad), IoError);
  std::ofstream(bad) << "# nothing but a comment\n";
  EXPECT_THROW(ReadPoseFile(bad), IoError);
  EXPECT_THROW(ReadPoseFile(TempPath("missing.txt")), IoError);
}

void ExpectError(const std::string& path, bool tum, IoErrorCode code, const std::string& needle) {
  try {
    tum ? ReadTum(path) : ReadKitti(path);
    FAIL() << "no error for " << path;
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Trajectory, MalformedLinesNameFileAndLine) {
  const std::string tum = TempPath("bad.tum");
  std::ofstream(tum) << "1 0 0 0 0 0 0 1\n2 0 0 zero 0 0 0 1\n";
  ExpectError(tum, true, IoErrorCode::kBadFormat, "bad.tum:2");
  std::ofstream(tum) << "1 0 0 0 0 0 0 1\n# ok\n3 0 0 0 0 0 1\n";
  ExpectError(tum, true, IoErrorCode::kBadFormat, "bad.tum:3: expected 8");
  std::ofstream(tum) << "1 0 0 0 0 0 0 0\n";
  ExpectError(tum, true, IoErrorCode::kBadFormat, "zero quaternion");
  const std::string kitti = TempPath("bad.txt");
  std::ofstream(kitti) << "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n";
  ExpectError(kitti, false, IoErrorCode::kBadFormat, "bad.txt:2: not a rotation");
  ExpectError(TempPath("none.tum"), true, IoErrorCode::kFileMissing, "none.tum");
}

TEST(Trajectory, UnwritablePathThrows) {
  EXPECT_THROW(WriteTum("/nonexistent-dir/x.tum", SomePoses()), IoError);
  EXPECT_THROW(TumWriter("/nonexistent-dir/x.tum"), IoError);
}

}  // namespace
}  // namespace ealio::io
