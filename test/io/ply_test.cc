#include "io/ply.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

template <typename T>
void Append(std::string* bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes->append(raw, sizeof(T));
}

// A binary little-endian file as CloudCompare writes scans, with a double time and a uchar
// between the fields read.
std::string BinaryPly(int points, int written) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment a scan\nelement vertex " +
                  std::to_string(points) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar ring\n"
                  "property float scalar_intensity\nproperty double time\nend_header\n";
  for (int i = 0; i < written; ++i) {
    Append(&s, 0.5f * i);
    Append(&s, -1.0f * i);
    Append(&s, 2.0f);
    Append(&s, static_cast<std::uint8_t>(i % 16));
    Append(&s, 0.25f * i);
    Append(&s, 1.7e9 + 0.1 * i);
  }
  return s;
}

TEST(Ply, ReadsBinaryLittleEndianWithExtraProperties) {
  const std::string path = testing::TempPath("binary.ply");
  WriteText(path, BinaryPly(5, 5));
  const std::vector<PcdPoint> points = ReadPly(path);
  ASSERT_EQ(points.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(points[i].p, Eigen::Vector3f(0.5f * i, -1.0f * i, 2.0f));
    EXPECT_EQ(points[i].intensity, 0.25f * i);
    EXPECT_EQ(points[i].time, 1.7e9 + 0.1 * i);
  }
}

TEST(Ply, ReadsAsciiAndIgnoresTheFacesAfterTheVertices) {
  const std::string path = testing::TempPath("ascii.ply");
  WriteText(path,
            "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty double x\r\n"
            "property double y\r\nproperty double z\r\nelement face 1\r\n"
            "property list uchar int vertex_indices\r\nend_header\r\n1 2 3\r\n-4 5.5 6e-1\r\n"
            "3 0 1 1\r\n");
  const std::vector<PcdPoint> points = ReadPly(path);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].p, Eigen::Vector3f(-4.0f, 5.5f, 0.6f));
  EXPECT_EQ(points[0].intensity, 0.0f);
  EXPECT_TRUE(std::isnan(points[0].time));
}

TEST(Ply, BadInputIsOneClearError) {
  const auto code_of = [](const std::string& text) {
    const std::string path = testing::TempPath("bad.ply");
    WriteText(path, text);
    try {
      ReadPly(path);
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return e.code();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return IoErrorCode::kCorrupt;
  };
  EXPECT_EQ(code_of(BinaryPly(5, 3)), IoErrorCode::kTruncated);
  EXPECT_EQ(code_of("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n1 2 3\n4 5\n"),
            IoErrorCode::kTruncated);
  EXPECT_EQ(code_of("PLY file\n"), IoErrorCode::kBadFormat);
  EXPECT_EQ(code_of("ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
                    "end_header\n"),
            IoErrorCode::kBadFormat);
  EXPECT_EQ(code_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "end_header\n1 2\n"),
            IoErrorCode::kBadFormat);  // no z
  EXPECT_EQ(code_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"),
            IoErrorCode::kBadFormat);  // no end_header
  EXPECT_EQ(code_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n"),
            IoErrorCode::kBadFormat);
  // A corrupt count asks for no memory: it is checked against the file first.
  std::string huge = BinaryPly(5, 5);
  huge.replace(huge.find("vertex 5"), 8, "vertex 99999999999");
  EXPECT_EQ(code_of(huge), IoErrorCode::kTruncated);
  EXPECT_EQ(code_of("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
                    "property float y\nproperty float z\nend_header"),
            IoErrorCode::kTruncated);  // the header ends the file
  try {
    ReadPly(testing::TempPath("missing.ply"));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kFileMissing);
  }
}

TEST(CloudFile, PicksTheReaderByTheExtension) {
  EXPECT_TRUE(IsCloudFile("a/scan_000.pcd"));
  EXPECT_TRUE(IsCloudFile("scan.PLY"));
  EXPECT_FALSE(IsCloudFile("times.txt"));
  EXPECT_FALSE(IsCloudFile("ply"));
  const std::string ply = testing::TempPath("pick.ply");
  WriteText(ply, BinaryPly(2, 2));
  EXPECT_EQ(ReadCloudFile(ply).size(), 2u);
  const std::string pcd = testing::TempPath("pick.pcd");
  WritePcd(pcd, std::vector<PcdPoint>(3));
  EXPECT_EQ(ReadCloudFile(pcd).size(), 3u);
  try {
    ReadCloudFile(testing::TempPath("scan.bin"));
    ADD_FAILURE() << "a .bin file was read";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadFormat);
    EXPECT_NE(std::string(e.what()).find("expected .pcd or .ply"), std::string::npos);
  }
}

}  // namespace
}  // namespace ealio::io
