#include "eval/map_eval.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "eval/eval_error.h"
#include "eval/json_text.h"
#include "io/io_error.h"

namespace ealio::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The q-quantile with linear interpolation between order statistics (numpy's default).
double Quantile(std::vector<double> v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  const double a = v[lo];
  const double b = hi == lo ? a : *std::min_element(v.begin() + lo + 1, v.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

void CheckParams(const MapEvalParams& p) {
  if (!(p.near >= 0.0) || !(p.far >= p.near) || !std::isfinite(p.far) || !(p.bin_seconds > 0.0) ||
      !std::isfinite(p.bin_seconds)) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "map evaluation needs 0 <= near <= far and a finite bin_seconds > 0");
  }
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string Num(double v, int precision = 6) { return JsonNumber(v, precision); }
std::string Stamp(double t) { return JsonStamp(t, 6); }
std::string Quote(const std::string& s) { return JsonQuote(s); }

std::string StatsJson(const MapDistanceStats& s) {
  std::ostringstream os;
  os << "{\"count\": " << s.count << ", \"mean\": " << Num(s.mean)
     << ", \"median\": " << Num(s.median) << ", \"p95\": " << Num(s.p95)
     << ", \"max\": " << Num(s.max) << ", \"beyond_near\": " << Num(s.beyond_near)
     << ", \"beyond_far\": " << Num(s.beyond_far) << "}";
  return os.str();
}

std::string ScansJson(const std::vector<ScanFlags>& scans) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < scans.size(); ++i) {
    os << (i ? ", " : "") << "{\"time\": " << Stamp(scans[i].time)
       << ", \"s_deg\": " << Num(scans[i].s_deg) << ", \"gated\": " << scans[i].gated
       << ", \"inserted\": " << scans[i].inserted << "}";
  }
  return os.str() + "]";
}

}  // namespace

std::vector<double> MapDistances(const std::vector<Eigen::Vector3d>& points,
                                 const std::function<double(const Eigen::Vector3d&)>& distance) {
  std::vector<double> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) out.push_back(distance(p));
  return out;
}

MapDistanceStats ComputeMapStats(const std::vector<double>& d, const MapEvalParams& params) {
  CheckParams(params);
  if (d.empty()) throw EvalError(EvalErrorCode::kEmptyTrajectory, "the map has no points");
  MapDistanceStats s;
  s.count = d.size();
  double sum = 0.0;
  std::size_t near = 0, far = 0;
  for (const double v : d) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw EvalError(EvalErrorCode::kBadPose, "a map point distance is negative or not finite");
    }
    sum += v;
    near += v > params.near;
    far += v > params.far;
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(d.size());
  s.mean = sum / n;
  s.median = Quantile(d, 0.5);
  s.p95 = Quantile(d, 0.95);
  s.beyond_near = static_cast<double>(near) / n;
  s.beyond_far = static_cast<double>(far) / n;
  return s;
}

MapEvalResult EvaluateMap(const std::vector<double>& distances, const std::vector<double>& times,
                          const MapEvalParams& params, const std::vector<ScanFlags>& scans) {
  if (distances.size() != times.size()) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "map evaluation: " + std::to_string(distances.size()) + " distances for " +
                        std::to_string(times.size()) + " times");
  }
  MapEvalResult r;
  r.params = params;
  r.overall = ComputeMapStats(distances, params);
  double t0 = std::numeric_limits<double>::infinity();
  for (const double t : times) t0 = std::isfinite(t) ? std::min(t0, t) : t0;
  // Bin k holds [t0 + k w, t0 + (k + 1) w).
  std::map<long long, std::vector<double>> by_bin;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) {
      ++r.untimed;
      continue;
    }
    by_bin[static_cast<long long>(std::floor((times[i] - t0) / params.bin_seconds))].push_back(
        distances[i]);
  }
  for (const auto& [k, d] : by_bin) {
    MapTimeBin bin;
    bin.t_begin = t0 + static_cast<double>(k) * params.bin_seconds;
    bin.t_end = bin.t_begin + params.bin_seconds;
    bin.stats = ComputeMapStats(d, params);
    for (const ScanFlags& s : scans) {
      if (s.time >= bin.t_begin && s.time < bin.t_end) bin.scans.push_back(s);
    }
    r.bins.push_back(std::move(bin));
  }
  return r;
}

std::vector<ScanFlags> ReadScanFlags(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::IoError(io::IoErrorCode::kFileMissing, "cannot open " + path);
  std::string line;
  if (!std::getline(in, line)) {
    throw io::IoError(io::IoErrorCode::kBadFormat, path + ": empty, no header line");
  }
  const std::vector<std::string> header = SplitCsv(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      throw io::IoError(io::IoErrorCode::kBadFormat, path + ": no column '" + name + "'");
    }
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_time = column("time"), c_sdeg = column("s_deg"), c_gated = column("gated"),
                    c_inserted = column("inserted");
  std::vector<ScanFlags> out;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsv(line);
    const std::string where = path + ":" + std::to_string(number);
    if (f.size() != header.size()) {
      throw io::IoError(io::IoErrorCode::kBadFormat, where + ": " + std::to_string(f.size()) +
                                                         " fields, the header has " +
                                                         std::to_string(header.size()));
    }
    auto number_at = [&](std::size_t c, const char* name, double fallback) {
      if (f[c].empty()) return fallback;
      try {
        std::size_t used = 0;
        const double v = std::stod(f[c], &used);
        if (used == f[c].size()) return v;
      } catch (const std::exception&) {
      }
      throw io::IoError(io::IoErrorCode::kBadFormat,
                        where + ": column " + name + " is not a number: '" + f[c] + "'");
    };
    ScanFlags s;
    s.time = number_at(c_time, "time", kNaN);
    if (!std::isfinite(s.time)) {
      throw io::IoError(io::IoErrorCode::kBadFormat, where + ": no time");
    }
    s.s_deg = number_at(c_sdeg, "s_deg", kNaN);
    s.gated = number_at(c_gated, "gated", 0.0) != 0.0;
    s.inserted = number_at(c_inserted, "inserted", 0.0) != 0.0;
    out.push_back(s);
  }
  return out;
}

void WriteMapEvalJson(const std::string& path, const MapEvalResult& r,
                      const MapEvalSources& sources) {
  std::ofstream out(path);
  if (!out) throw EvalError(EvalErrorCode::kWriteFailed, "cannot open " + path + " for writing");
  out << "{\n  \"map\": " << Quote(sources.map) << ",\n  \"scene\": " << Quote(sources.scene)
      << ",\n  \"trajectory\": " << Quote(sources.trajectory)
      << ", \"align\": " << Quote(sources.align) << ",\n  \"near\": " << Num(r.params.near)
      << ", \"far\": " << Num(r.params.far) << ", \"bin_seconds\": " << Num(r.params.bin_seconds)
      << ",\n  \"untimed\": " << r.untimed << ",\n  \"overall\": " << StatsJson(r.overall)
      << ",\n  \"bins\": [";
  for (std::size_t i = 0; i < r.bins.size(); ++i) {
    const MapTimeBin& b = r.bins[i];
    int gated = 0;
    for (const ScanFlags& s : b.scans) gated += s.gated;
    out << (i ? "," : "") << "\n    {\"t_begin\": " << Stamp(b.t_begin)
        << ", \"t_end\": " << Stamp(b.t_end) << ", \"stats\": " << StatsJson(b.stats)
        << ",\n     \"scans_gated\": " << gated << ", \"scans\": " << ScansJson(b.scans) << "}";
  }
  out << "\n  ]\n}\n";
  out.flush();
  if (!out) throw EvalError(EvalErrorCode::kWriteFailed, "writing " + path + " failed");
}

std::string FormatMapTable(const MapEvalResult& r) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  os << "map points " << r.overall.count << " (untimed " << r.untimed << ")\n"
     << "distance to the true surfaces (m): mean " << r.overall.mean << "  median "
     << r.overall.median << "  p95 " << r.overall.p95 << "  max " << r.overall.max << "\n"
     << "beyond " << r.params.near << " m: " << 100.0 * r.overall.beyond_near << " %   beyond "
     << r.params.far << " m: " << 100.0 * r.overall.beyond_far << " %\n";
  // The bins holding the most ghosts first: where to look.
  std::vector<const MapTimeBin*> worst;
  for (const MapTimeBin& b : r.bins) worst.push_back(&b);
  std::stable_sort(worst.begin(), worst.end(), [](const MapTimeBin* a, const MapTimeBin* b) {
    return a->stats.beyond_far * a->stats.count > b->stats.beyond_far * b->stats.count;
  });
  if (worst.size() > 5) worst.resize(5);
  if (!worst.empty() && worst.front()->stats.beyond_far > 0.0) {
    os << "bins with the most points beyond " << r.params.far << " m:\n";
    for (const MapTimeBin* b : worst) {
      if (b->stats.beyond_far == 0.0) break;
      os << "  [" << std::setprecision(2) << b->t_begin << ", " << b->t_end << ")  "
         << b->stats.count << " points, " << std::setprecision(2) << 100.0 * b->stats.beyond_far
         << " % beyond, mean " << std::setprecision(4) << b->stats.mean << " m\n";
    }
  }
  return os.str();
}

}  // namespace ealio::eval
