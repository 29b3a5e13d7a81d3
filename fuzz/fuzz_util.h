// Shared by the fuzz targets: the few lines each would otherwise repeat.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/types.h"

namespace ealio::fuzz {

// An invariant the code under test promises. A violation is a silent wrong answer, which is
// as much a bug as a crash, so it aborts and libFuzzer keeps the input.
#define EALIO_FUZZ_CHECK(cond)                                                          \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)

// The readers under test open files by path, so the input goes to a file of this process
// (one per process, so that -fork and -jobs workers do not share it), rewritten every run.
inline const std::string& WriteInputFile(const std::uint8_t* data, std::size_t size,
                                         const char* suffix) {
  static const std::string path = [suffix] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir && *dir ? dir : "/tmp") + "/ealio_fuzz_" +
                    std::to_string(::getpid()) + suffix;
    static std::string to_remove;
    to_remove = p;
    std::atexit([] { std::remove(to_remove.c_str()); });
    return p;
  }();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// What every decoded LidarScan promises the odometry: finite coordinates and times, each
// point inside [time_begin, time_end].
inline void CheckScan(const LidarScan& scan) {
  EALIO_FUZZ_CHECK(std::isfinite(scan.time_begin) && std::isfinite(scan.time_end));
  EALIO_FUZZ_CHECK(scan.time_begin <= scan.time_end);
  for (const LidarPoint& p : scan.points) {
    EALIO_FUZZ_CHECK(p.p_lidar.allFinite());
    EALIO_FUZZ_CHECK(std::isfinite(p.time));
    EALIO_FUZZ_CHECK(p.time >= scan.time_begin && p.time <= scan.time_end);
  }
}

}  // namespace ealio::fuzz
