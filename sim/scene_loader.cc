#include "sim/scene_loader.h"

#include <cstdlib>
#include <filesystem>
#include <set>

#include "io/config_dir.h"
#include "sim/constants.h"
#include "sim/path_spline.h"
#include "sim/random.h"
#include "sim/scene_builders.h"
#include "sim/sim_error.h"
#include "sim/yaml_reader.h"

#ifndef EALIO_SIM_CONFIG_DIR
#define EALIO_SIM_CONFIG_DIR ""
#endif
#ifndef EALIO_SIM_INSTALL_CONFIG_DIR
#define EALIO_SIM_INSTALL_CONFIG_DIR ""
#endif

namespace ealio::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

Material ReadMaterial(const YamlReader& r, Material m) {
  m.reflectivity = r.Double("reflectivity", m.reflectivity);
  m.return_prob = r.Double("return_prob", m.return_prob);
  return m;
}

GroundRegion ReadRegion(const YamlReader& r) {
  r.CheckKeys({"center", "size", "yaw"});
  GroundRegion g;
  g.center = r.Vec2("center");
  g.size = r.Vec2("size");
  g.yaw = DegToRad(r.Double("yaw", 0.0));
  if (!(g.size.minCoeff() > 0.0)) r.Fail("size", "must be positive");
  return g;
}

Vector2d Range(const YamlReader& r, const std::string& key, const Vector2d& fallback) {
  const Vector2d v = r.Vec2(key, fallback);
  if (v.x() > v.y()) r.Fail(key, "expected [min, max] with min <= max");
  return v;
}

HeightFieldParams ReadGround(const YamlReader& r, const std::vector<double>& bounds) {
  r.CheckKeys(
      {"resolution", "roughness", "reflectivity", "base_height", "slope", "undulations", "voids"});
  HeightFieldParams g;
  g.min = Vector2d(bounds[0], bounds[1]);
  g.max = Vector2d(bounds[2], bounds[3]);
  g.resolution = r.Double("resolution", g.resolution);
  g.roughness = r.Double("roughness", g.roughness);
  g.terrain.base_height = r.Double("base_height", 0.0);
  const Vector2d slope = r.Vec2("slope", Vector2d::Zero());
  g.terrain.slope_x = slope.x();
  g.terrain.slope_y = slope.y();
  if (r.Has("undulations")) {
    const YamlReader list = r["undulations"];
    for (size_t i = 0; i < list.size(); ++i) {
      const YamlReader u = list[i];
      u.CheckKeys({"amplitude", "wavelength", "direction", "phase"});
      Undulation w{u.Double("amplitude"), u.Double("wavelength"),
                   DegToRad(u.Double("direction", 0.0)), DegToRad(u.Double("phase", 0.0))};
      if (!(w.wavelength > 0.0)) u.Fail("wavelength", "must be positive");
      g.terrain.undulations.push_back(w);
    }
  }
  if (r.Has("voids")) {
    const YamlReader list = r["voids"];
    for (size_t i = 0; i < list.size(); ++i) g.voids.push_back(ReadRegion(list[i]));
  }
  return g;
}

void ReadObjects(const YamlReader& root, const HeightField& ground,
                 const std::vector<Vector2d>& keep_out, Rng* rng, Scene* scene) {
  auto each = [&](const char* key, auto fn) {
    if (!root.Has(key)) return;
    const YamlReader list = root[key];
    for (size_t i = 0; i < list.size(); ++i) fn(list[i]);
  };
  each("boxes", [&](const YamlReader& r) {
    r.CheckKeys({"center", "size", "yaw", "base", "reflectivity"});
    const Vector2d c = r.Vec2("center");
    const Vector3d size = r.Vec3("size", Vector3d::Ones());
    const double z = GroundHeight(ground, c) + r.Double("base", 0.0) + 0.5 * size.z();
    scene->AddBox(Vector3d(c.x(), c.y(), z), size, DegToRad(r.Double("yaw", 0.0)),
                  ReadMaterial(r, Material{0.4, 1.0}));
  });
  each("walls", [&](const YamlReader& r) {
    r.CheckKeys({"from", "to", "height", "thickness", "base", "reflectivity"});
    WallParams w;
    w.from = r.Vec2("from"), w.to = r.Vec2("to");
    w.height = r.Double("height", w.height), w.thickness = r.Double("thickness", w.thickness);
    w.base = r.Double("base", w.base);
    w.material = ReadMaterial(r, w.material);
    AddWall(w, ground, scene);
  });
  each("cylinders", [&](const YamlReader& r) {
    r.CheckKeys({"base", "z", "axis", "radius", "length", "capped", "reflectivity"});
    const Vector2d b = r.Vec2("base");
    const Vector3d base(b.x(), b.y(), GroundHeight(ground, b) + r.Double("z", 0.0));
    scene->AddCylinder(base, r.Vec3("axis", Vector3d::UnitZ()), r.Double("radius"),
                       r.Double("length"), r.Bool("capped", true),
                       ReadMaterial(r, Material{0.3, 1.0}));
  });
  auto read_posts = [&](const YamlReader& r, PostRowParams p) {
    p.spacing = r.Double("spacing", p.spacing), p.radius = r.Double("radius", p.radius);
    p.height = r.Double("height", p.height), p.base = r.Double("base", p.base);
    p.rail = r.Bool("rail", p.rail);
    p.material = ReadMaterial(r, p.material);
    return p;
  };
  each("posts", [&](const YamlReader& r) {
    r.CheckKeys({"from", "to", "spacing", "radius", "height", "base", "rail", "reflectivity"});
    PostRowParams p = read_posts(r, PostRowParams());
    p.from = r.Vec2("from"), p.to = r.Vec2("to");
    AddPostRow(p, ground, scene);
  });
  auto vegetation = [&](const YamlReader& r, bool trees) {
    r.CheckKeys({"region", "count", "min_spacing", "trunk_radius", "height", "crown_radius",
                 "crown_flatness", "density", "leaf_size", "return_prob", "reflectivity",
                 "leaf_reflectivity", "clearance"});
    VegetationParams v;
    v.keep_out = keep_out;
    v.clearance = r.Double("clearance", v.clearance);
    if (!trees) v.trunk_radius.setZero(), v.height = Vector2d(0.3, 0.8);
    v.region = ReadRegion(r["region"]);
    v.count = r.Int("count", v.count);
    v.min_spacing = r.Double("min_spacing", v.min_spacing);
    if (trees) v.trunk_radius = Range(r, "trunk_radius", v.trunk_radius);
    v.height = Range(r, "height", v.height);
    v.crown_radius = Range(r, "crown_radius", v.crown_radius);
    v.crown_flatness = r.Double("crown_flatness", v.crown_flatness);
    v.density = r.Double("density", v.density);
    v.leaf_size = r.Double("leaf_size", v.leaf_size);
    v.return_prob = r.Double("return_prob", v.return_prob);
    v.trunk.reflectivity = r.Double("reflectivity", v.trunk.reflectivity);
    v.leaf_reflectivity = r.Double("leaf_reflectivity", v.leaf_reflectivity);
    AddVegetation(v, ground, rng, scene);
  };
  each("trees", [&](const YamlReader& r) { vegetation(r, true); });
  each("bushes", [&](const YamlReader& r) { vegetation(r, false); });
  each("tunnels", [&](const YamlReader& r) {
    r.CheckKeys(
        {"from", "to", "width", "height", "thickness", "round", "lamp_spacing", "reflectivity"});
    TunnelParams t;
    t.from = r.Vec2("from"), t.to = r.Vec2("to");
    t.width = r.Double("width", t.width), t.height = r.Double("height", t.height);
    t.thickness = r.Double("thickness", t.thickness), t.round = r.Bool("round", t.round);
    t.lamp_spacing = r.Double("lamp_spacing", t.lamp_spacing);
    t.material = ReadMaterial(r, t.material);
    AddTunnel(t, ground, scene);
  });
  each("bridges", [&](const YamlReader& r) {
    r.CheckKeys({"from", "to", "width", "thickness", "railing", "reflectivity"});
    BridgeParams b;
    b.from = r.Vec2("from"), b.to = r.Vec2("to");
    b.width = r.Double("width", b.width), b.thickness = r.Double("thickness", b.thickness);
    b.material = ReadMaterial(r, b.material);
    if (r.Has("railing")) {
      const YamlReader rr = r["railing"];
      rr.CheckKeys({"spacing", "radius", "height", "rail", "reflectivity"});
      b.railing = read_posts(rr, b.railing);
    }
    AddBridge(b, ground, scene);
  });
}

std::vector<StopParams> ReadStops(const YamlReader& list) {
  std::vector<StopParams> stops;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader r = list[i];
    r.CheckKeys({"at", "duration"});
    stops.push_back({r.Double("at"), r.Double("duration")});
  }
  return stops;
}

TrajectoryParams ReadTrajectory(const YamlReader& r) {
  r.CheckKeys({"waypoints", "speed", "speed_variation", "speed_period", "static_duration",
               "accel_duration", "start_distance", "mount_height", "style", "vibration_height",
               "vibration_angle", "sway_angle", "bob_height", "stops"});
  TrajectoryParams t;
  t.waypoints = r["waypoints"].Points2();
  t.cruise_speed = r.Double("speed", t.cruise_speed);
  t.speed_variation = r.Double("speed_variation", t.speed_variation);
  t.speed_period = r.Double("speed_period", t.speed_period);
  t.static_duration = r.Double("static_duration", t.static_duration);
  t.accel_duration = r.Double("accel_duration", t.accel_duration);
  t.start_distance = r.Double("start_distance", t.start_distance);
  t.mount_height = r.Double("mount_height", t.mount_height);
  const std::string style = r.String("style", "wheeled");
  if (style == "wheeled") {
    t.style = MotionStyle::kWheeled;
  } else if (style == "handheld") {
    t.style = MotionStyle::kHandheld;
  } else {
    r.Fail("style", "expected wheeled or handheld, got '" + style + "'");
  }
  t.vibration_height = r.Double("vibration_height", t.vibration_height);
  t.vibration_angle = r.Double("vibration_angle", t.vibration_angle);
  t.sway_angle = r.Double("sway_angle", t.sway_angle);
  t.bob_height = r.Double("bob_height", t.bob_height);
  if (t.static_duration < 2.0) r.Fail("static_duration", "must be at least 2 s");
  if (r.Has("stops")) t.stops = ReadStops(r["stops"]);
  return t;
}

// Every trajectory is built once here, so that a path the platform cannot drive (a turn
// tighter than its minimum radius) or a stop the path cannot hold (past its end,
// overlapping another) is an error naming this file and trajectory, not a failure later in
// a run.
void CheckDrivable(const YamlReader& r, const TrajectoryParams& t, const TerrainParams& terrain) {
  try {
    const Trajectory check(t, terrain, 1);
  } catch (const SimError& e) {
    r.Fail("", TrajectoryErrorReason(e));
  }
}

}  // namespace

SceneSpec LoadSceneFile(const std::string& file) {
  const YamlReader root = YamlReader::Load(file);
  root.CheckKeys({"name", "description", "seed", "bounds", "ground", "boxes", "walls", "cylinders",
                  "posts", "trees", "bushes", "tunnels", "bridges", "trajectories"});
  SceneSpec spec;
  spec.file = file;
  spec.name = root.String("name");
  spec.description = root.String("description", "");
  spec.seed = static_cast<std::uint64_t>(root.Int("seed", 1));
  const std::vector<double> bounds = root.Doubles("bounds");
  if (bounds.size() != 4) root.Fail("bounds", "expected [xmin, ymin, xmax, ymax]");
  const HeightFieldParams gp = ReadGround(root["ground"], bounds);
  spec.terrain = gp.terrain;
  const YamlReader trajectories = root["trajectories"];
  for (const std::string& name : trajectories.Keys()) {
    spec.trajectories[name] = ReadTrajectory(trajectories[name]);
    CheckDrivable(trajectories[name], spec.trajectories[name], spec.terrain);
  }
  if (spec.trajectories.empty()) root.Fail("trajectories", "needs at least one trajectory");
  try {
    // Points along every path, every 0.5 m, that vegetation keeps clear of.
    std::vector<Vector2d> keep_out;
    for (const auto& [name, t] : spec.trajectories) {
      const PathSpline path(t.waypoints);
      for (double s = 0.0; s < path.length(); s += 0.5) {
        Vector2d p, tangent;
        path.Evaluate(s, &p, &tangent);
        keep_out.push_back(p);
      }
    }
    auto scene = std::make_shared<Scene>();
    scene->name = spec.name;
    HeightField ground(gp, MixBits(spec.seed));
    const Material ground_material = ReadMaterial(root["ground"], Material{0.2, 1.0});
    Rng rng(MixBits(spec.seed + 1));
    ReadObjects(root, ground, keep_out, &rng, scene.get());
    scene->SetGround(std::move(ground), ground_material);
    scene->Build();
    spec.scene = scene;
  } catch (const SimError& e) {
    const std::string what = e.what();
    if (what.rfind(file, 0) == 0) throw;
    throw SimError(file + ": " + what);
  }
  return spec;
}

std::string DefaultConfigDir() { return io::ShippedConfigDir(); }

std::string ResolveSceneFile(const std::string& name_or_path, const std::string& config_dir) {
  namespace fs = std::filesystem;
  const bool is_path = fs::path(name_or_path).extension() == ".yaml";
  const fs::path file =
      is_path ? fs::path(name_or_path) : fs::path(config_dir) / "scenes" / (name_or_path + ".yaml");
  if (fs::is_regular_file(file)) return file.string();
  std::set<std::string> known;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(config_dir) / "scenes", ec)) {
    if (e.path().extension() == ".yaml") known.insert(e.path().stem().string());
  }
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw SimError("unknown scene '" + name_or_path + "': no file " + file.string() +
                 " (known scenes: " + (list.empty() ? "none" : list) + ")");
}

}  // namespace ealio::sim
