#include "sim/suite.h"

#include <filesystem>
#include <set>

#include "sim/sim_error.h"
#include "sim/yaml_reader.h"

namespace ealio::sim {
namespace {

std::vector<Stretch> ReadStretches(const YamlReader& list, double duration) {
  std::vector<Stretch> stretches;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader r = list[i];
    r.CheckKeys({"from", "to", "kind"});
    Stretch s{r.Double("from"), r.Double("to"), r.String("kind")};
    if (!(s.from >= 0.0 && s.from < s.to && s.to <= duration)) {
      r.Fail("", "expected 0 <= from < to <= the sequence's duration");
    }
    const std::set<std::string> kinds = {"tunnel", "sparse", "blank_wall", "open", "stop"};
    if (!kinds.count(s.kind)) {
      r.Fail("kind", "expected tunnel, sparse, blank_wall, open or stop, got '" + s.kind + "'");
    }
    stretches.push_back(s);
  }
  return stretches;
}

}  // namespace

Suite LoadSuite(const std::string& name_or_path, const std::string& config_dir) {
  namespace fs = std::filesystem;
  const bool is_path = fs::path(name_or_path).extension() == ".yaml";
  const std::string file =
      is_path ? name_or_path
              : (fs::path(config_dir) / "suites" / (name_or_path + ".yaml")).string();
  if (!fs::is_regular_file(file)) {
    throw SimError("unknown suite '" + name_or_path + "': no file " + file);
  }
  const YamlReader root = YamlReader::Load(file);
  root.CheckKeys({"name", "description", "sequences"});
  Suite suite;
  suite.file = file;
  suite.name = root.String("name");
  const YamlReader list = root["sequences"];
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader r = list[i];
    r.CheckKeys({"name", "scene", "trajectory", "sensor", "duration", "seed", "speed", "style",
                 "difficulty", "why", "stretches"});
    SequenceSpec s;
    s.name = r.String("name");
    s.scene = r.String("scene");
    s.trajectory = r.String("trajectory", "");
    s.sensor = r.String("sensor", s.sensor);
    s.duration = r.Double("duration");
    const int seed = r.Int("seed", 1);
    if (seed < 0) r.Fail("seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    s.speed = r.Double("speed", 0.0);
    s.style = r.String("style", "");
    s.difficulty = r.Int("difficulty", 0);
    s.why = r.String("why", "");
    if (!(s.duration > 0.0)) r.Fail("duration", "must be positive");
    if (!names.insert(s.name).second) r.Fail("name", "duplicate sequence '" + s.name + "'");
    if (r.Has("stretches")) suite.stretches[s.name] = ReadStretches(r["stretches"], s.duration);
    suite.sequences.push_back(s);
  }
  return suite;
}

const SequenceSpec& FindSequence(const Suite& suite, const std::string& name) {
  std::string list;
  for (const SequenceSpec& s : suite.sequences) {
    if (s.name == name) return s;
    list += (list.empty() ? "" : ", ") + s.name;
  }
  throw SimError(suite.file + ": no sequence '" + name + "' (has: " + list + ")");
}

}  // namespace ealio::sim
