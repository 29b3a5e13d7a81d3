// Builders of small, deterministic inputs for the io tests.
#pragma once

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/types.h"
#include "io/bag_reader.h"
#include "io/io_error.h"

namespace ealio::io::testing {

// A fresh path under the build tree for the running test.
inline std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string test = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : test) {
    if (c == '/') c = '_';
  }
  const std::string dir = std::string(EALIO_BINARY_DIR) + "/test_io_tmp";
  std::system(("mkdir -p '" + dir + "'").c_str());
  const std::string path = dir + "/" + test + "_" + name;
  std::remove(path.c_str());
  return path;
}

// A scan of n points over [t0, t0 + 0.1] s with distinct, exactly representable fields.
inline LidarScan MakeScan(double t0, int n) {
  LidarScan scan;
  scan.time_begin = t0;
  scan.time_end = t0 + 0.1 * (n - 1) / std::max(n, 1);
  for (int i = 0; i < n; ++i) {
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(0.5f * i, -0.25f * i, 1.0f + 0.125f * i);
    p.time = t0 + 0.1 * i / std::max(n, 1);
    p.intensity = static_cast<float>(i % 200);
    p.tag = static_cast<std::uint8_t>(i % 3 == 0 ? 0x10 : 0);
    p.line = static_cast<std::uint8_t>(i % 6);
    scan.points.push_back(p);
  }
  return scan;
}

inline ImuSample MakeImu(double t, int i) {
  ImuSample s;
  s.time = t;
  s.acc = Eigen::Vector3d(0.1 * i, -0.2, 9.80665);
  s.gyro = Eigen::Vector3d(0.01, 0.02 * i, -0.03);
  return s;
}

inline std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// What reading a whole bag gave: the messages before the end or the error, and the error.
struct Outcome {
  int messages = 0;
  bool threw = false;
  IoErrorCode code = IoErrorCode::kCorrupt;
  std::string what;
  bool indexed = true;  // read through the bag's index (when it did not throw)
};

inline Outcome ReadAll(const std::string& path, const BagReaderParams& params) {
  Outcome out;
  try {
    BagReader reader(path, params);
    BagMessage msg;
    while (reader.Next(&msg)) ++out.messages;
    out.indexed = reader.stats().indexed;
  } catch (const IoError& e) {
    out.threw = true;
    out.code = e.code();
    out.what = e.what();
  }
  return out;
}

inline Outcome ReadAll(const std::string& path) { return ReadAll(path, BagReaderParams()); }

}  // namespace ealio::io::testing
