// The command-line front end every tool shares: `--help` (or `-h`) prints the tool's usage and
// its own flags, not gflags' internal ones (flagfile, tab completion, the help variants), and
// exits 0; everything else goes to gflags.
#pragma once

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

namespace ealio::apps {

inline bool AsksForHelp(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-help" || a == "-h" || a == "--helpfull") return true;
  }
  return false;
}

// The flags defined in the tool's own source file (`source`: its __FILE__), one per line:
// name, default and description.
inline void PrintOwnFlags(const std::string& usage, const char* source, std::ostream& out) {
  out << "usage: " << usage << "\n\nflags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);  // sorted by name
  const std::string own = source;
  for (const gflags::CommandLineFlagInfo& f : flags) {
    if (f.filename != own) continue;
    std::string value = f.default_value;
    if (f.type == "string") value = "\"" + value + "\"";
    out << "  --" << f.name << " (" << f.type << ", default " << value << ")\n      "
        << f.description << "\n";
  }
}

// SetUsageMessage and ParseCommandLineFlags, with the help above. `source` is the calling
// tool's __FILE__, where its flags are defined.
inline void ParseFlags(int* argc, char*** argv, const std::string& usage, const char* source) {
  gflags::SetUsageMessage(usage);
  if (AsksForHelp(*argc, *argv)) {
    PrintOwnFlags(usage, source, std::cout);
    std::exit(0);
  }
  gflags::ParseCommandLineFlags(argc, argv, true);
}

}  // namespace ealio::apps
