// ealio_eval: APE and RPE of an estimated trajectory against ground truth, with the
// definitions of evo_ape / evo_rpe, so that figures compare with published tables.
//
//   ealio_eval --est run/trajectory.tum --ref gt.tum --align se3 --out run
//   ealio_eval --est run/trajectory.tum --ref_bag seq.bag --ref_topic /gt_poses
//              --extrinsic "x y z qx qy qz qw" --align origin --out run   (one line)
//
// Writes <out>/ape.json and <out>/ape_per_pose.csv and prints a table. Exits 1 with one
// message naming the cause on bad input (missing or malformed file, no matched poses, ...),
// 2 on a usage error (a missing or bad flag).
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "eval/eval_error.h"
#include "eval/evaluate.h"
#include "eval/frames.h"
#include "eval/report.h"
#include "io/bag_reader.h"
#include "io/io_error.h"
#include "io/trajectory.h"

DEFINE_string(est, "", "estimated trajectory file (TUM or KITTI, see --format)");
DEFINE_string(ref, "", "reference trajectory file (TUM or KITTI)");
DEFINE_string(ref_bag, "",
              "bag (ROS1 .bag, rosbag2 folder, .db3 or .mcap) holding the reference as "
              "geometry_msgs/PoseStamped");
DEFINE_string(ref_topic, "/gt_poses", "topic of the reference poses in --ref_bag");
DEFINE_string(format, "tum", "format of --est and --ref: tum or kitti (KITTI: time = index)");
DEFINE_string(align, "se3", "alignment: se3 (evo -a), sim3 (evo -as), origin, none");
DEFINE_double(t_max_diff, 0.01, "maximum stamp difference of an associated pair, s");
DEFINE_double(t_offset, 0.0, "offset added to the estimate's stamps, s");
DEFINE_double(delta, 10.0, "RPE: path length between the poses of a pair, m; <= 0: no RPE");
DEFINE_bool(all_pairs, false, "RPE: all pairs (evo --all_pairs) instead of consecutive pairs");
DEFINE_bool(pairs_from_reference, false, "RPE: select pairs on the reference path");
DEFINE_string(extrinsic, "", "T_est_ref \"x y z qx qy qz qw\": ref frame in the est frame");
DEFINE_string(out, "", "output folder for ape.json and ape_per_pose.csv (created)");
DEFINE_string(table, "", "suite table (ape_table.csv) to append a row to");
DEFINE_string(sequence, "", "sequence name for the --table row");
DEFINE_string(mode, "", "mode name (baseline, angle, full) for the --table row");

namespace {

using ealio::StampedPose;
namespace eval = ealio::eval;
namespace io = ealio::io;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<StampedPose> ReadTrajectory(const std::string& path) {
  if (FLAGS_format != "tum" && FLAGS_format != "kitti") {
    throw UsageError("--format must be tum or kitti, not \"" + FLAGS_format + "\"");
  }
  std::vector<StampedPose> poses = FLAGS_format == "tum" ? io::ReadTum(path) : io::ReadKitti(path);
  // Named here: the evaluation only knows it as the estimate or the reference.
  if (poses.empty()) throw io::IoError(io::IoErrorCode::kBadFormat, path + ": holds no poses");
  return poses;
}

eval::EvalParams ParamsFromFlags() {
  eval::EvalParams params;
  params.association.t_max_diff = FLAGS_t_max_diff;
  params.association.t_offset = FLAGS_t_offset;
  params.align = eval::ParseAlignMode(FLAGS_align);
  if (!FLAGS_extrinsic.empty()) params.T_est_ref = eval::ParseExtrinsic(FLAGS_extrinsic);
  params.compute_rpe = FLAGS_delta > 0.0;
  params.rpe.delta = FLAGS_delta;
  params.rpe.all_pairs = FLAGS_all_pairs;
  params.rpe.pairs_from_reference = FLAGS_pairs_from_reference;
  return params;
}

int Run() {
  if (FLAGS_est.empty()) throw UsageError("--est is required");
  if (FLAGS_ref.empty() == FLAGS_ref_bag.empty()) {
    throw UsageError("give exactly one of --ref and --ref_bag");
  }
  if (!FLAGS_table.empty() && (FLAGS_sequence.empty() || FLAGS_mode.empty())) {
    throw UsageError("--table needs --sequence and --mode");
  }
  const eval::EvalParams params = ParamsFromFlags();
  const std::vector<StampedPose> est = ReadTrajectory(FLAGS_est);
  std::vector<std::string> reader_warnings;
  const std::vector<StampedPose> ref =
      FLAGS_ref.empty() ? io::ReadPoseStream(FLAGS_ref_bag, FLAGS_ref_topic, &reader_warnings)
                        : ReadTrajectory(FLAGS_ref);
  for (const std::string& w : reader_warnings) std::cerr << "ealio_eval: warning: " << w << "\n";
  if (ref.empty() && !FLAGS_ref_bag.empty()) {
    throw io::IoError(io::IoErrorCode::kBadFormat,
                      "no poses on " + FLAGS_ref_topic + " in " + FLAGS_ref_bag);
  }
  const eval::EvalResult result = eval::Evaluate(est, ref, params);
  std::cout << eval::FormatTable(result);
  if (!FLAGS_out.empty()) {
    std::filesystem::create_directories(FLAGS_out);
    const std::filesystem::path out(FLAGS_out);
    const std::string ref_source =
        FLAGS_ref.empty() ? FLAGS_ref_bag + ":" + FLAGS_ref_topic : FLAGS_ref;
    eval::WriteApeJson((out / "ape.json").string(), result, {FLAGS_est, ref_source});
    eval::WritePerPoseCsv((out / "ape_per_pose.csv").string(), result);
    std::cout << "wrote " << (out / "ape.json").string() << " and "
              << (out / "ape_per_pose.csv").string() << "\n";
  }
  if (!FLAGS_table.empty()) {
    eval::AppendApeTableRow(FLAGS_table, FLAGS_sequence, FLAGS_mode, result.ape.trans);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(
      &argc, &argv,
      "APE/RPE of an estimated trajectory against ground truth (evo definitions)\n"
      "  ealio_eval --est trajectory.tum --ref gt.tum [--align se3|sim3|origin|none] --out DIR",
      __FILE__);
  try {
    return Run();
  } catch (const eval::EvalError& e) {
    std::cerr << "ealio_eval: " << eval::ToString(e.code()) << ": " << e.what() << "\n";
    if (e.code() == eval::EvalErrorCode::kBadParameter) return 2;  // a flag, not the data
  } catch (const io::IoError& e) {
    std::cerr << "ealio_eval: " << io::ToString(e.code()) << ": " << e.what() << "\n";
  } catch (const UsageError& e) {  // the rule of every tool: a usage error is 2
    std::cerr << "ealio_eval: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "ealio_eval: " << e.what() << "\n";
  }
  return 1;
}
