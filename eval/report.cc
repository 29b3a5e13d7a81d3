#include "eval/report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "eval/eval_error.h"
#include "eval/json_text.h"

namespace ealio::eval {
namespace {

// Fewer RPE pairs than this get a hint under the table.
constexpr std::size_t kFewRpePairs = 10;

std::string Num(double v, int precision = 12) { return JsonNumber(v, precision); }
// Stamps (Unix seconds ~1.7e9) keep nanoseconds.
std::string Stamp(double t) { return JsonStamp(t, 9); }
std::string Quote(const std::string& s) { return JsonQuote(s); }

std::string StatsJson(const ErrorStats& s, const std::string& indent) {
  std::ostringstream os;
  os << "{\n"
     << indent << "  \"count\": " << s.count << ",\n"
     << indent << "  \"rmse\": " << Num(s.rmse) << ",\n"
     << indent << "  \"mean\": " << Num(s.mean) << ",\n"
     << indent << "  \"median\": " << Num(s.median) << ",\n"
     << indent << "  \"std\": " << Num(s.std) << ",\n"
     << indent << "  \"min\": " << Num(s.min) << ",\n"
     << indent << "  \"max\": " << Num(s.max) << ",\n"
     << indent << "  \"sse\": " << Num(s.sse) << "\n"
     << indent << "}";
  return os.str();
}

std::string AlignmentJson(const EvalResult& r) {
  const Sim3& T = r.alignment;
  std::ostringstream os;
  os << "{\n    \"mode\": " << Quote(ToString(r.params.align)) << ",\n    \"rotation\": [";
  for (int i = 0; i < 3; ++i) {
    os << (i ? ", " : "") << "[" << Num(T.R(i, 0), 15) << ", " << Num(T.R(i, 1), 15) << ", "
       << Num(T.R(i, 2), 15) << "]";
  }
  os << "],\n    \"translation\": [" << Num(T.t.x(), 15) << ", " << Num(T.t.y(), 15) << ", "
     << Num(T.t.z(), 15) << "],\n    \"scale\": " << Num(T.s, 15) << "\n  }";
  return os.str();
}

std::string AssociationJson(const EvalResult& r) {
  const AssociationParams& a = r.params.association;
  std::ostringstream os;
  os << "{\n    \"t_max_diff\": " << Num(a.t_max_diff) << ",\n    \"t_offset\": " << Num(a.t_offset)
     << ",\n    \"est_poses\": " << r.num_est << ",\n    \"ref_poses\": " << r.num_ref
     << ",\n    \"matched\": " << r.association.est.size()
     << ",\n    \"max_abs_dt\": " << Num(r.association.max_abs_dt) << "\n  }";
  return os.str();
}

std::string ExtrinsicJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  std::ostringstream os;
  os << "[" << Num(T.translation().x(), 15) << ", " << Num(T.translation().y(), 15) << ", "
     << Num(T.translation().z(), 15) << ", " << Num(q.x(), 15) << ", " << Num(q.y(), 15) << ", "
     << Num(q.z(), 15) << ", " << Num(q.w(), 15) << "]";
  return os.str();
}

std::string RpeJson(const EvalResult& r) {
  const RpeParams& p = r.params.rpe;
  std::ostringstream os;
  os << "{\n    \"delta\": " << Num(p.delta) << ",\n    \"delta_unit\": \"m\",\n"
     << "    \"pairing\": " << Quote(p.all_pairs ? "all_pairs" : "consecutive") << ",\n"
     << "    \"rel_delta_tol\": " << Num(p.rel_delta_tol) << ",\n"
     << "    \"pairs_from\": " << Quote(p.pairs_from_reference ? "reference" : "estimate");
  if (r.has_rpe) {
    os << ",\n    \"pairs\": " << r.rpe.pairs.size()
       << ",\n    \"trans\": " << StatsJson(r.rpe.trans, "    ")
       << ",\n    \"rot_deg\": " << StatsJson(r.rpe.rot_deg, "    ");
  } else {
    os << ",\n    \"skipped\": " << Quote(r.rpe_skipped.empty() ? "not requested" : r.rpe_skipped);
  }
  os << "\n  }";
  return os.str();
}

std::ofstream OpenForWrite(const std::string& path, std::ios::openmode mode = std::ios::out) {
  std::ofstream out(path, mode);
  if (!out) throw EvalError(EvalErrorCode::kWriteFailed, "cannot open " + path + " for writing");
  return out;
}

void Finish(std::ofstream& out, const std::string& path) {
  out.flush();
  if (!out) throw EvalError(EvalErrorCode::kWriteFailed, "writing " + path + " failed");
}

void StatsRow(std::ostringstream& os, const std::string& name, const ErrorStats& s) {
  os << std::left << std::setw(18) << name << std::right << std::fixed << std::setprecision(4);
  for (const double v : {s.rmse, s.mean, s.median, s.std, s.min, s.max}) os << std::setw(11) << v;
  os << std::setw(8) << s.count << "\n";
}

void CheckCsvField(const std::string& value, const std::string& what) {
  if (value.empty() || value.find_first_of(",\"\n\r") != std::string::npos) {
    throw EvalError(EvalErrorCode::kBadParameter, "ape table: " + what + " \"" + value +
                                                      "\" is empty or holds , \" or a newline");
  }
}

}  // namespace

std::string FormatTable(const EvalResult& r) {
  std::ostringstream os;
  os << "matched " << r.association.est.size() << " of " << r.num_est << " estimated / "
     << r.num_ref << " reference poses (t_max_diff " << r.params.association.t_max_diff
     << " s, max |dt| " << r.association.max_abs_dt << " s), alignment "
     << ToString(r.params.align);
  if (r.params.align == AlignMode::kSim3) os << " (scale " << r.alignment.s << ")";
  os << "\n" << std::left << std::setw(18) << "metric" << std::right;
  for (const char* h : {"rmse", "mean", "median", "std", "min", "max"}) os << std::setw(11) << h;
  os << std::setw(8) << "n"
     << "\n";
  StatsRow(os, "APE trans (m)", r.ape.trans);
  StatsRow(os, "APE rot (deg)", r.ape.rot_deg);
  if (r.has_rpe) {
    std::ostringstream name;
    name << "RPE/" << r.params.rpe.delta << "m (m)";
    StatsRow(os, name.str(), r.rpe.trans);
    StatsRow(os, "RPE rot (deg)", r.rpe.rot_deg);
    // A few pairs make a statistic of noise: say how to get more.
    if (r.rpe.pairs.size() < kFewRpePairs) {
      char delta[32];
      std::snprintf(delta, sizeof(delta), "%g", r.params.rpe.delta);
      os << "RPE: only " << r.rpe.pairs.size() << " pair" << (r.rpe.pairs.size() == 1 ? "" : "s")
         << " of " << delta << " m of path; a shorter --delta (or --all_pairs) gives more\n";
    }
  } else if (!r.rpe_skipped.empty()) {
    os << "RPE skipped: " << r.rpe_skipped << "\n";
  }
  return os.str();
}

void WriteApeJson(const std::string& path, const EvalResult& r, const ReportInfo& info) {
  std::ofstream out = OpenForWrite(path);
  out << "{\n  \"est\": " << Quote(info.est_source) << ",\n  \"ref\": " << Quote(info.ref_source)
      << ",\n  \"association\": " << AssociationJson(r)
      << ",\n  \"extrinsic_est_ref\": " << ExtrinsicJson(r.params.T_est_ref)
      << ",\n  \"alignment\": " << AlignmentJson(r)
      << ",\n  \"ape_trans\": " << StatsJson(r.ape.trans, "  ")
      << ",\n  \"ape_rot_deg\": " << StatsJson(r.ape.rot_deg, "  ")
      << ",\n  \"rpe\": " << RpeJson(r) << "\n}\n";
  Finish(out, path);
}

void WritePerPoseCsv(const std::string& path, const EvalResult& r) {
  std::ofstream out = OpenForWrite(path);
  out << "time,x,y,z,ref_x,ref_y,ref_z,trans_error,rot_error_deg\n" << std::setprecision(10);
  for (std::size_t k = 0; k < r.est_aligned.size(); ++k) {
    const Eigen::Vector3d& p = r.est_aligned[k].p;
    const Eigen::Vector3d& q = r.association.ref[k].p;
    out << Stamp(r.est_aligned[k].time) << "," << p.x() << "," << p.y() << "," << p.z() << ","
        << q.x() << "," << q.y() << "," << q.z() << "," << r.ape.trans_error[k] << ","
        << r.ape.rot_error_deg[k] << "\n";
  }
  Finish(out, path);
}

void AppendApeTableRow(const std::string& path, const std::string& sequence,
                       const std::string& mode, const ErrorStats& s) {
  CheckCsvField(sequence, "sequence");
  CheckCsvField(mode, "mode");
  bool empty = true;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    empty = !in || in.tellg() <= 0;
  }
  std::ofstream out = OpenForWrite(path, std::ios::out | std::ios::app);
  if (empty) out << "sequence,mode,rmse,mean,max\n";
  out << sequence << "," << mode << "," << Num(s.rmse) << "," << Num(s.mean) << "," << Num(s.max)
      << "\n";
  Finish(out, path);
}

}  // namespace ealio::eval
