// Result files and tables of an evaluation: the human table, ape.json, ape_per_pose.csv, and
// rows of the suite table ape_table.csv that scripts/plot_run.py --suite reads.
#pragma once

#include <string>

#include "eval/evaluate.h"
#include "eval/statistics.h"

namespace ealio::eval {

// Where the trajectories came from, recorded in ape.json.
struct ReportInfo {
  std::string est_source;
  std::string ref_source;
};

// A fixed-width table of APE (and RPE, when computed) statistics, for stdout.
std::string FormatTable(const EvalResult& result);

// ape.json: inputs, association (matched pairs, max |dt|), extrinsic, alignment (mode, R, t,
// s), APE translation and rotation statistics, RPE statistics or the reason it was skipped.
// Throws EvalError(kWriteFailed) naming the path.
void WriteApeJson(const std::string& path, const EvalResult& result, const ReportInfo& info);

// ape_per_pose.csv with header
//   time,x,y,z,ref_x,ref_y,ref_z,trans_error,rot_error_deg
// one row per associated pose; time is the estimate's stamp, x y z its aligned position.
void WritePerPoseCsv(const std::string& path, const EvalResult& result);

// Appends "sequence,mode,rmse,mean,max" (APE translation, m) to the suite table at `path`,
// writing that header first when the file is new or empty. Throws EvalError(kWriteFailed),
// or kBadParameter if sequence or mode is empty or holds a comma, quote or newline.
void AppendApeTableRow(const std::string& path, const std::string& sequence,
                       const std::string& mode, const ErrorStats& ape_trans);

}  // namespace ealio::eval
