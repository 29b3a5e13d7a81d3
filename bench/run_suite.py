#!/usr/bin/python3
"""The suite runner: the paper's tables on ealio's simulated suite.

Generates each sequence of a suite once (cached by name and seed), runs ealio in every mode
R times, evaluates each run against the simulator's ground truth (origin alignment, as the
iG-LIO and EA-LIO papers do on BotanicGarden), and writes into the results folder:
  ape_rmse.md, ape_max.md, ape_mean.md   the paper's three tables (best per row in bold),
                                         with the average reduction of full against baseline
  timing.md                              per-scan time median/p99, real-time factor, stage
                                         breakdown, peak resident memory
  map_accuracy.md                        the map against the true surfaces (ealio_map_eval):
                                         mean distance, fractions beyond 0.10 m and 0.30 m
  ape_table.csv, results.json            every number, per run; a run ealio_run calls degraded
                                         (the LiDAR constrained too few scans) is marked so
  machine.txt                            CPU, cores, compiler, build type

  bench/run_suite.py [--suite default] [--modes baseline,angle,full] [--repeat 5]
                     [--build build] [--cache ./ealio_suite_data] [--out ./ealio_suite_results]
                     [--sensor avia|vlp16|mid360|avia+vlp16] [--quick] [--all-repeats]
                     [--map-at-truth]
--quick runs the short demo sequence once per mode (the CI smoke). --sensor replaces every
sequence's sensor (same scene, motion, seed and duration) and runs the shipped config that
fits it (SENSOR_CONFIGS); the trajectory is then written in the config's ground-truth frame
(ealio_run --frame gt), the frame of the simulated ground truth. --map-at-truth lays every
run's map at the sequence's ground truth (ealio_run --map_poses): the registration's error
without the error of the map the odometry lays itself (machine.txt says so).
ealio is deterministic, so once two runs of a mode give byte-identical trajectories the
remaining repeats would too: they are counted, not run (results.json says how many ran), which
keeps the whole suite at R = 5 within 30 minutes on 2 cores. --all-repeats runs every one; a
difference between runs is reported either way.
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The shipped config that runs each simulated rig unchanged (ealio_sim prints it, meta.yaml
# records it): the BotanicGarden rigs carry the dataset's calibration and ground-truth frame.
SENSOR_CONFIGS = {"avia": "sim_avia.yaml", "mid360": "mid360.yaml",
                  "vlp16": "botanic_garden_vlp16.yaml", "avia+vlp16": "botanic_garden_avia.yaml"}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--suite", default="default",
                   help="a suite of config/suites (default, degeneracy, seeds, stops) or a suite file")
    p.add_argument("--sequences", default="", help="comma-separated subset (empty: all)")
    p.add_argument("--modes", default="baseline,angle,full", help="comma-separated modes")
    p.add_argument("--repeat", type=int, default=5,
                   help="runs per mode (two byte-identical runs stand for the rest)")
    p.add_argument("--build", default=os.path.join(ROOT, "build"),
                   help="the build folder holding apps/")
    p.add_argument("--config", default="",
                   help="the config every run uses (default: config/sim_avia.yaml, or the "
                   "--sensor's)")
    p.add_argument("--sensor", default="", choices=[""] + sorted(SENSOR_CONFIGS),
                   help="every sequence through this sensor (empty: each sequence's own)")
    p.add_argument("--cache", default=os.path.join(os.getcwd(), "ealio_suite_data"),
                   help="generated sequences, reused by seed (in the current folder)")
    p.add_argument("--out", default=os.path.join(os.getcwd(), "ealio_suite_results"),
                   help="tables and runs (in the current folder)")
    p.add_argument("--pin", type=int, default=-1,
                   help="run ealio_run on this core alone (taskset -c); -1: unpinned")
    p.add_argument("--threads", type=int, default=-1,
                   help="ealio_run --threads (-1: the config's; 0: every core it may run on)")
    p.add_argument("--quick", action="store_true", help="the demo sequence, once per mode")
    p.add_argument("--map-at-truth", action="store_true",
                   help="lay each run's map at the ground truth (ealio_run --map_poses)")
    p.add_argument("--all-repeats", action="store_true",
                   help="run every repeat even after two identical runs")
    return p.parse_args()


# ealio_run's exit code for a degraded run (the LiDAR constrained too few scans): a result of
# the sequence, reported in the tables, not a failure of the runner.
EXIT_DEGRADED = 3


def run(cmd, log, accept=(0,)):
    """Runs cmd, appending its output to log; returns (wall seconds, peak RSS in MB, exit
    code). An exit code outside `accept` stops the runner."""
    t0 = time.monotonic()
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        proc = subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    code = os.waitstatus_to_exitcode(status)
    if code not in accept:
        sys.exit("run_suite: command failed (see %s): %s" % (log, " ".join(cmd)))
    return time.monotonic() - t0, usage.ru_maxrss / 1024.0, code


def suite_sequences(args):
    """(name, seed) of the suite's sequences, read from its YAML file."""
    import yaml  # Debian's python3-yaml
    path = args.suite if args.suite.endswith(".yaml") else os.path.join(
        ROOT, "config", "suites", args.suite + ".yaml")
    with open(path) as f:
        suite = yaml.safe_load(f)
    return [(s["name"], str(s.get("seed", 1))) for s in suite["sequences"]]


def app(args, name):
    return os.path.join(args.build, "apps", name)


def generate(args, name, seed, log):
    suffix = "_" + args.sensor.replace("+", "_") if args.sensor else ""
    folder = os.path.join(args.cache, "%s_seed%s%s" % (name, seed, suffix))
    if not os.path.exists(os.path.join(folder, "meta.yaml")):
        cmd = [app(args, "ealio_sim"), "--suite", args.suite, "--sequence", name, "--out", folder]
        run(cmd + (["--sensor", args.sensor] if args.sensor else []), log)
    return folder


def run_mode(args, data, run_dir, mode, log):
    cmd = [app(args, "ealio_run"), "--bag", os.path.join(data, "sequence.bag"),
           "--config", args.config, "--out", run_dir, "--mode", mode, "--progress=false"]
    if args.sensor:
        cmd.append("--frame=gt")
    if args.threads >= 0:
        cmd.append("--threads=%d" % args.threads)
    if args.map_at_truth:
        cmd.append("--map_poses=" + os.path.join(data, "ground_truth.tum"))
    if args.pin >= 0:
        cmd = ["taskset", "-c", str(args.pin)] + cmd
    wall, rss, code = run(cmd, log, accept=(0, EXIT_DEGRADED))
    run([app(args, "ealio_eval"), "--est", os.path.join(run_dir, "trajectory.tum"),
         "--ref", os.path.join(data, "ground_truth.tum"), "--align", "origin", "--delta", "0",
         "--out", run_dir], log)
    with open(os.path.join(run_dir, "ape.json")) as f:
        ape = json.load(f)["ape_trans"]
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    if args.map_at_truth and "map_poses" not in summary:
        sys.exit("run_suite: %s did not lay its map at the ground truth" % run_dir)
    result = {"rmse": ape["rmse"], "max": ape["max"], "mean": ape["mean"], "wall_s": wall,
              "peak_rss_mb": rss, "summary": summary, "trajectory": trajectory_bytes(run_dir),
              "degraded": code == EXIT_DEGRADED}
    result.update(map_accuracy(args, data, run_dir, log))
    return result


def map_accuracy(args, data, run_dir, log):
    """The run's map against the sequence's true surfaces (ealio_map_eval's overall figures)."""
    run([app(args, "ealio_map_eval"), "--map", os.path.join(run_dir, "map.pcd"),
         "--sequence", data, "--scans", os.path.join(run_dir, "scans.csv"), "--out", run_dir,
         "--write_points=false"], log)
    with open(os.path.join(run_dir, "map_eval.json")) as f:
        overall = json.load(f)["overall"]
    return {"map_mean": overall["mean"], "map_beyond_010": overall["beyond_near"],
            "map_beyond_030": overall["beyond_far"], "map_points": overall["count"]}


def trajectory_bytes(run_dir):
    with open(os.path.join(run_dir, "trajectory.tum"), "rb") as f:
        return f.read()


def table(results, seqs, modes, metric):
    """A Markdown table of metric per sequence x mode, best per row in bold."""
    lines = ["| sequence | " + " | ".join(modes) + " |",
             "|---|" + "---|" * len(modes)]
    for name, _ in seqs:
        vals = [statistics.mean(r[metric] for r in results[name][m]) for m in modes]
        best = min(vals)
        cells = [("**%.3f**" if v == best else "%.3f") % v +
                 (" (degraded)" if any(r.get("degraded") for r in results[name][m]) else "")
                 for v, m in zip(vals, modes)]
        lines.append("| %s | %s |" % (name, " | ".join(cells)))
    if "baseline" in modes and "full" in modes:
        red = []
        for name, _ in seqs:
            b = statistics.mean(r[metric] for r in results[name]["baseline"])
            f = statistics.mean(r[metric] for r in results[name]["full"])
            red.append((b - f) / b * 100.0 if b > 0 else 0.0)
        lines.append("")
        mean = statistics.mean(red)
        lines.append("On average over the sequences, `full` is %s than `baseline` by %.1f %%."
                     % ("better" if mean >= 0 else "worse", abs(mean)))
    return "\n".join(lines) + "\n"


def timing_table(results, seqs, modes):
    lines = ["Per-scan time of the first run of each mode; the stage columns are means in ms, "
             "'undistort + preprocess' the undistortion, downsampling, covariances and normals.",
             "",
             "| sequence | mode | median ms | p99 ms | real-time x | undistort + preprocess ms |"
             " associate ms | solve ms | degeneracy ms | map ms | peak RSS MB |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, _ in seqs:
        for m in modes:
            r = results[name][m][0]
            s = r["summary"]
            st = s["stage_mean_ms"]
            rtf = s["duration_s"] / r["wall_s"] if r["wall_s"] > 0 else 0.0
            lines.append("| %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.1f | %.0f |"
                         % (name, m, s["time_ms"]["median"], s["time_ms"]["p99"], rtf,
                            st["preprocess"] + st["undistort"], st["associate"], st["solve"],
                            st["degeneracy"], st["map"], max(x["peak_rss_mb"] for x in results[name][m])))
    return "\n".join(lines) + "\n"


def machine_line(args):
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = [l.split(":", 1)[1].strip() for l in f if l.startswith("model name")][0]
    except (OSError, IndexError):
        pass
    build_type, compiler = "?", None
    try:
        with open(os.path.join(args.build, "CMakeCache.txt")) as f:
            for l in f:
                if l.startswith("CMAKE_BUILD_TYPE:"):
                    build_type = l.split("=", 1)[1].strip()
                if l.startswith("CMAKE_CXX_COMPILER:"):
                    compiler = l.split("=", 1)[1].strip()
    except OSError:
        pass  # a build folder holding apps/ alone: the machine line says "compiler unknown"
    cxx = "compiler unknown"
    if compiler:
        try:
            cxx = subprocess.run([compiler, "--version"], capture_output=True,
                                 text=True).stdout.split("\n")[0]
        except OSError:
            pass
    pin = "ealio_run pinned to core %d" % args.pin if args.pin >= 0 else "unpinned"
    threads = ("config's threads" if args.threads < 0 else
               "--threads=%d" % args.threads)
    line = "%s, %d cores, %s, %s build, %s, %s" % (cpu, os.cpu_count(), cxx, build_type, pin,
                                                  threads)
    if args.map_at_truth:
        line += ", the map laid at the ground truth (ealio_run --map_poses)"
    return line


def main():
    args = parse_args()
    if not args.config:
        args.config = os.path.join(ROOT, "config", SENSOR_CONFIGS[args.sensor or "avia"])
    os.makedirs(args.out, exist_ok=True)
    log = os.path.join(args.out, "run_suite.log")
    open(log, "w").close()
    modes = args.modes.split(",")
    repeat = 1 if args.quick else args.repeat
    seqs = suite_sequences(args)
    if args.quick:
        seqs = [s for s in seqs if s[0] == "demo"]
    else:
        wanted = args.sequences.split(",") if args.sequences else None
        seqs = [s for s in seqs if (s[0] in wanted if wanted else s[0] != "demo")]
    if not seqs:
        sys.exit("run_suite: no sequence selected")
    if args.pin >= 0 and args.pin >= os.cpu_count():
        sys.exit("run_suite: --pin %d, but this machine has cores 0-%d" % (args.pin,
                                                                       os.cpu_count() - 1))
    results, nondeterministic = {}, []
    for name, seed in seqs:
        print("run_suite: %s (seed %s)" % (name, seed), flush=True)
        data = generate(args, name, seed, log)
        results[name] = {}
        for m in modes:
            runs = []
            for k in range(repeat):
                if (k >= 2 and not args.all_repeats and
                        runs[0]["trajectory"] == runs[1]["trajectory"]):
                    runs.append(dict(runs[1], counted_from_run=1))
                    continue
                runs.append(run_mode(args, data, os.path.join(args.out, "runs", name, "%s_%d" % (m, k)), m, log))
                print("  %-8s run %d: APE RMSE %.3f m, median %.1f ms/scan" % (
                    m, k, runs[-1]["rmse"], runs[-1]["summary"]["time_ms"]["median"]), flush=True)
            if any(r["trajectory"] != runs[0]["trajectory"] for r in runs):
                nondeterministic.append("%s/%s" % (name, m))
            elif repeat > 2 and not args.all_repeats:
                print("  %-8s runs 2..%d: identical to run 1, counted without running" % (
                    m, repeat - 1), flush=True)
            results[name][m] = runs
    write_outputs(args, results, seqs, modes, nondeterministic)


def write_outputs(args, results, seqs, modes, nondeterministic):
    titles = {"rmse": "APE RMSE (m)", "max": "APE max (m)", "mean": "APE mean (m)"}
    for metric, title in titles.items():
        with open(os.path.join(args.out, "ape_%s.md" % metric), "w") as f:
            f.write("# %s, origin alignment\n\n" % title + table(results, seqs, modes, metric))
    with open(os.path.join(args.out, "timing.md"), "w") as f:
        f.write("# Per-scan time (first run of each mode)\n\n" + timing_table(results, seqs, modes))
    with open(os.path.join(args.out, "map_accuracy.md"), "w") as f:
        f.write("# Map accuracy against the true surfaces\n")
        for metric, title in (("map_mean", "mean distance of the map points (m)"),
                              ("map_beyond_010", "fraction of the map points beyond 0.10 m"),
                              ("map_beyond_030", "fraction beyond 0.30 m (ghosts)")):
            f.write("\n## %s\n\n" % title + table(results, seqs, modes, metric))
    with open(os.path.join(args.out, "ape_table.csv"), "w") as f:
        f.write("sequence,mode,rmse,mean,max\n")
        for name, _ in seqs:
            for m in modes:
                rs = results[name][m]
                f.write("%s,%s,%.6f,%.6f,%.6f\n" % (name, m, statistics.mean(r["rmse"] for r in rs),
                                                     statistics.mean(r["mean"] for r in rs),
                                                     statistics.mean(r["max"] for r in rs)))
    machine = machine_line(args)
    if args.sensor:
        machine += ", every sequence through the %s with %s" % (args.sensor,
                                                               os.path.basename(args.config))
    with open(os.path.join(args.out, "machine.txt"), "w") as f:
        f.write(machine + "\n")
    for rs in results.values():
        for runs in rs.values():
            for r in runs:
                r.pop("trajectory")
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"machine": machine, "nondeterministic": nondeterministic, "results": results}, f, indent=1)
    print(open(os.path.join(args.out, "ape_rmse.md")).read())
    print("machine: " + machine)
    if nondeterministic:
        print("run_suite: repeated runs differed for: " + ", ".join(nondeterministic))
    print("run_suite: tables in " + args.out)


if __name__ == "__main__":
    main()
