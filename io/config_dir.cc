#include "io/config_dir.h"

#include <cstdlib>
#include <filesystem>

namespace ealio::io {

std::string ShippedConfigDir() {
  if (const char* env = std::getenv("EALIO_CONFIG_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  namespace fs = std::filesystem;
  for (const char* dir : {EALIO_SOURCE_CONFIG_DIR, EALIO_INSTALL_CONFIG_DIR}) {
    if (*dir != '\0' && fs::is_directory(fs::path(dir) / "scenes")) return dir;
  }
  return "config";
}

}  // namespace ealio::io
