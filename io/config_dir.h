// Where the shipped config/ folder (sensor configs, scenes, suites) is found, for every
// tool that reads it: $EALIO_CONFIG_DIR if set, else the source tree's config/ (compiled
// in), else the installed share/ealio/config, else "config" (relative to the working
// directory).
#pragma once

#include <string>

namespace ealio::io {

std::string ShippedConfigDir();

}  // namespace ealio::io
