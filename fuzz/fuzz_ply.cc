// Any bytes as a PLY file (io::ReadPly). The reader promises the vertices or one io::IoError;
// a crash, a sanitizer report, a huge allocation from a corrupt count, or more points than the
// header announced is a bug.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "io/io_error.h"
#include "io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = ealio::fuzz::WriteInputFile(data, size, ".ply");
  try {
    const std::vector<ealio::io::PcdPoint> points = ealio::io::ReadPly(path);
    // A vertex takes at least a byte of the file.
    EALIO_FUZZ_CHECK(points.size() <= size);
  } catch (const ealio::io::IoError&) {
  }
  return 0;
}
