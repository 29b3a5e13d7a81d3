#!/usr/bin/python3
"""Plots of one ealio run folder, or of a suite of runs.

Run folder mode (PNG files are written into the folder):
    plot_run.py RUN_DIR [--ref ground_truth.tum] [--max_points 200000]
reads, when present,
    trajectory.tum      estimated trajectory (TUM: t x y z qx qy qz qw)
    ground_truth.tum    reference trajectory (or --ref PATH)
    ape_per_pose.csv    ealio_eval's per-pose errors (time,x,y,z,ref_x,ref_y,ref_z,
                        trans_error,rot_error_deg; x y z are the aligned estimate)
    scans.csv           one row a scan, with at least time,s_r,s_t,s_angle,s_deg,gated
    map.pcd             the map (PCD with x y z [intensity] float32, binary or ascii)
and writes trajectory_top.png, ape_time.png, scores.png, map_top.png for the inputs it has.

Suite mode:
    plot_run.py --suite results/DIR
reads DIR/ape_table.csv (or the CSV file given) with header
    sequence,mode,rmse,mean,max
(APE translation in m, one row a sequence and mode, as ealio_eval --table appends them) and
writes ape_suite.png into DIR: APE RMSE as bars grouped by sequence, one bar per mode.

Needs Debian's python3-numpy and python3-matplotlib; without them it prints a "skipped" line
and exits 0, so that scripts calling it keep going.
"""

import argparse
import csv
import json
import os
import re
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as err:  # The plots are optional; the run's results are not.
    print("plot_run: skipped (numpy/matplotlib not available for %s: %s; "
          "apt-get install python3-matplotlib)" % (sys.executable, err))
    sys.exit(0)


class InputError(Exception):
    """A file that exists but cannot be read as its format says."""


# ---------------------------------------------------------------------------- readers

def read_tum(path):
    """Returns an (n, 8) array t x y z qx qy qz qw; '#' lines and blank lines are skipped."""
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            values = line.replace(",", " ").split()
            if len(values) != 8:
                raise InputError("%s:%d: expected 8 numbers, found %d" % (path, number, len(values)))
            try:
                rows.append([float(v) for v in values])
            except ValueError:
                raise InputError("%s:%d: not a number in %r" % (path, number, line))
    if not rows:
        raise InputError("%s: no poses" % path)
    return np.array(rows)


def read_csv_columns(path, required):
    """Returns {column: float array} of a CSV with a header; `required` columns must exist."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in required if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError("%s: missing column(s) %s" % (path, ", ".join(missing)))
        columns = {name: [] for name in reader.fieldnames}
        for number, row in enumerate(reader, 2):
            for name in reader.fieldnames:
                if row[name] in ("", None):  # no value, e.g. the scores of an IMU-only scan
                    columns[name].append(float("nan"))
                    continue
                try:
                    columns[name].append(float(row[name]))
                except (TypeError, ValueError):
                    if name in required:
                        raise InputError("%s:%d: column %s is not a number" % (path, number, name))
                    columns[name].append(float("nan"))
    return {name: np.array(values) for name, values in columns.items()}


_PCD_TYPES = {("F", 4): "f4", ("F", 8): "f8", ("I", 1): "i1", ("I", 2): "i2", ("I", 4): "i4",
              ("U", 1): "u1", ("U", 2): "u2", ("U", 4): "u4"}


def read_pcd(path):
    """Returns a numpy structured array of a PCD file (DATA binary or ascii)."""
    header = {}
    with open(path, "rb") as f:
        while True:
            line = f.readline()
            if not line:
                raise InputError("%s: no DATA line in the PCD header" % path)
            text = line.decode("ascii", "replace").strip()
            if not text or text.startswith("#"):
                continue
            key, _, value = text.partition(" ")
            header[key.upper()] = value.split()
            if key.upper() == "DATA":
                break
        body = f.read()
    try:
        # PCL names padding fields "_"; numpy needs unique names.
        fields = [f if f != "_" else "_pad%d" % i for i, f in enumerate(header["FIELDS"])]
        sizes = [int(s) for s in header["SIZE"]]
        types = header["TYPE"]
        counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
        points = int(header["POINTS"][0])
        dtype = np.dtype([(name, _PCD_TYPES[(t, s)], (c,) if c > 1 else ())
                          for name, s, t, c in zip(fields, sizes, types, counts)])
    except (KeyError, ValueError) as err:
        raise InputError("%s: unsupported PCD header (%s)" % (path, err))
    kind = header["DATA"][0].lower()
    if kind == "binary":
        if len(body) < points * dtype.itemsize:
            raise InputError("%s: %d points announced, data holds %d bytes"
                             % (path, points, len(body)))
        return np.frombuffer(body, dtype=dtype, count=points)
    if kind == "ascii":
        table = np.loadtxt(body.decode("ascii").splitlines(), ndmin=2)
        out = np.zeros(table.shape[0], dtype=dtype)
        for i, name in enumerate(fields):
            out[name] = table[:, i]
        return out
    raise InputError("%s: PCD DATA %s is not supported (binary or ascii)" % (path, kind))


# ---------------------------------------------------------------------------- plots

def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("plot_run: wrote %s" % path)


def plot_trajectory_top(out_path, est, ref, ape, alignment):
    """(a) Top view: estimate (coloured by APE when ape_per_pose.csv exists) and reference."""
    fig, ax = plt.subplots(figsize=(7, 6))
    if ape is not None:
        ax.plot(ape["ref_x"], ape["ref_y"], "k--", lw=1, label="ground truth")
        sc = ax.scatter(ape["x"], ape["y"], c=ape["trans_error"], s=4, cmap="jet")
        # A grey proxy: the scatter's own legend marker would take one colour of the map.
        ax.plot([], [], "o", color="0.5", ms=4, label="estimate, coloured by APE")
        fig.colorbar(sc, ax=ax, label="APE (m)")
        frame = "ground-truth frame, estimate aligned (%s)" % alignment
    else:
        if ref is not None:
            ax.plot(ref[:, 1], ref[:, 2], "k--", lw=1, label="ground truth")
        if est is not None:
            ax.plot(est[:, 1], est[:, 2], "b-", lw=1, label="estimate (not aligned)")
        frame = "each in its own frame, not aligned"
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    ax.set_title("trajectory, top view\n%s" % frame, fontsize="medium")
    _save(fig, out_path)


def plot_ape_time(out_path, ape, alignment):
    """(b) Translation and rotation APE over time."""
    t = ape["time"] - ape["time"][0]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, ape["trans_error"], "b-", lw=1, label="translation (m)")
    rmse = float(np.sqrt(np.mean(ape["trans_error"] ** 2)))
    ax.axhline(rmse, color="b", ls=":", lw=1, label="RMSE %.3f m" % rmse)
    ax.set_xlabel("time since the first pose (s)")
    ax.set_ylabel("APE (m)")
    if "rot_error_deg" in ape:
        ax2 = ax.twinx()
        ax2.plot(t, ape["rot_error_deg"], "r-", lw=0.8, alpha=0.7)
        ax2.set_ylabel("rotation APE (deg, red)", color="r")
    ax.legend(loc="upper left")
    ax.set_title("APE over time (alignment: %s)" % alignment)
    _save(fig, out_path)


SCORE_LABELS = (("s_deg", "k-", "s_deg: fused score, eq. 15"),
                ("s_r", "r-", "s_r: rotation block, eq. 11"),
                ("s_t", "g-", "s_t: translation block, eq. 11"),
                ("s_angle", "b-", "s_angle: normals' agreement, eq. 14"))


def plot_scores(out_path, scans, tau):
    """(c) Degeneracy scores over time, the gate's tau, gated and forced scans marked."""
    t = scans["time"] - scans["time"][0]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, style, label in SCORE_LABELS:
        ax.plot(t, scans[name], style, lw=1 if name == "s_deg" else 0.7, label=label)
    if tau is not None:
        ax.axhline(tau, color="m", ls="--", lw=1, label="tau_global %.2f: the gate" % tau)
    gated = scans["gated"] > 0.5
    if np.any(gated):
        ax.plot(t[gated], scans["s_deg"][gated], "mx", ms=5,
                label="gated (%d of %d)" % (int(gated.sum()), gated.size))
    forced = scans["forced_insert"] > 0.5 if "forced_insert" in scans else np.zeros(0, bool)
    if np.any(forced):
        ax.plot(t[forced], scans["s_deg"][forced], "c^", ms=5,
                label="inserted despite the gate (%d)" % int(forced.sum()))
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("time since the first scan (s)")
    ax.set_ylabel("score (1: well constrained)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax.set_title("degeneracy scores (docs/scans_csv.md)")
    _save(fig, out_path)


def plot_map_top(out_path, cloud, est, max_points):
    """(d) The map from above, points coloured by height, with the estimated trajectory."""
    xyz = np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1).astype(float)
    xyz = xyz[np.all(np.isfinite(xyz), axis=1)]
    if xyz.shape[0] > max_points:  # a fixed stride keeps the picture deterministic
        xyz = xyz[:: int(np.ceil(xyz.shape[0] / max_points))]
    fig, ax = plt.subplots(figsize=(8, 7))
    if xyz.shape[0]:
        lo, hi = np.percentile(xyz[:, 2], [2, 98])
        sc = ax.scatter(xyz[:, 0], xyz[:, 1], c=xyz[:, 2], s=0.5, cmap="viridis",
                        vmin=lo, vmax=max(hi, lo + 1e-6), linewidths=0)
        fig.colorbar(sc, ax=ax, label="z (m)")
    if est is not None:
        ax.plot(est[:, 1], est[:, 2], "r-", lw=1, label="estimate")
        ax.legend(loc="best")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("map, top view, odometry frame (not aligned; %d points shown)" % xyz.shape[0],
                 fontsize="medium")
    _save(fig, out_path)


def plot_suite(out_path, rows):
    """APE RMSE per sequence as grouped bars, one bar per mode."""
    sequences = sorted({r["sequence"] for r in rows})
    modes = []
    for r in rows:  # keep the table's order of modes (baseline, angle, full, ...)
        if r["mode"] not in modes:
            modes.append(r["mode"])
    value = {(r["sequence"], r["mode"]): r["rmse"] for r in rows}
    width = 0.8 / max(len(modes), 1)
    x = np.arange(len(sequences))
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(sequences) * max(len(modes), 1) / 2), 4))
    for i, mode in enumerate(modes):
        heights = [value.get((s, mode), np.nan) for s in sequences]
        ax.bar(x + (i - (len(modes) - 1) / 2) * width, heights, width, label=mode)
    ax.set_xticks(x)
    ax.set_xticklabels(sequences, rotation=30, ha="right")
    ax.set_ylabel("APE RMSE (m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: it hides no bar
    ax.set_title("APE RMSE per sequence and mode")
    _save(fig, out_path)


# ---------------------------------------------------------------------------- modes

def read_suite_table(path):
    rows = []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in ("sequence", "mode", "rmse") if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError("%s: missing column(s) %s" % (path, ", ".join(missing)))
        for number, row in enumerate(reader, 2):
            try:
                rows.append({"sequence": row["sequence"], "mode": row["mode"],
                             "rmse": float(row["rmse"])})
            except (TypeError, ValueError):
                raise InputError("%s:%d: rmse is not a number" % (path, number))
    if not rows:
        raise InputError("%s: no rows" % path)
    return rows


def run_suite(target):
    table = target if os.path.isfile(target) else os.path.join(target, "ape_table.csv")
    if not os.path.isfile(table):
        raise InputError("%s: no ape_table.csv" % target)
    plot_suite(os.path.join(os.path.dirname(os.path.abspath(table)), "ape_suite.png"),
               read_suite_table(table))


def read_alignment(ape_json):
    """The alignment ealio_eval scored the APE with (ape.json), for the titles."""
    try:
        with open(ape_json) as f:
            return json.load(f)["alignment"]["mode"]
    except (OSError, ValueError, KeyError, TypeError):
        return "unknown"


def read_tau(summary_json):
    """map_update.tau_global of the config the run names in summary.json, or None."""
    try:
        with open(summary_json) as f:
            config = json.load(f)["config"]
        with open(config) as f:
            for line in f:
                m = re.match(r"\s+tau_global:\s*([0-9.eE+-]+)", line)
                if m:
                    return float(m.group(1))
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return None


def run_folder(run_dir, ref_path, max_points):
    if not os.path.isdir(run_dir):
        raise InputError("%s: not a folder" % run_dir)
    path = lambda name: os.path.join(run_dir, name)
    ref_path = ref_path or path("ground_truth.tum")
    est = read_tum(path("trajectory.tum")) if os.path.isfile(path("trajectory.tum")) else None
    ref = read_tum(ref_path) if os.path.isfile(ref_path) else None
    ape = None
    if os.path.isfile(path("ape_per_pose.csv")):
        ape = read_csv_columns(path("ape_per_pose.csv"),
                               ["time", "x", "y", "ref_x", "ref_y", "trans_error"])
    made = 0
    alignment = read_alignment(path("ape.json"))
    if est is not None or ref is not None or ape is not None:
        plot_trajectory_top(path("trajectory_top.png"), est, ref, ape, alignment)
        made += 1
    if ape is not None and ape["time"].size:
        plot_ape_time(path("ape_time.png"), ape, alignment)
        made += 1
    if os.path.isfile(path("scans.csv")):
        scans = read_csv_columns(path("scans.csv"),
                                 ["time", "s_r", "s_t", "s_angle", "s_deg", "gated"])
        if scans["time"].size:
            plot_scores(path("scores.png"), scans, read_tau(path("summary.json")))
            made += 1
    if os.path.isfile(path("map.pcd")):
        plot_map_top(path("map_top.png"), read_pcd(path("map.pcd")), est, max_points)
        made += 1
    if made == 0:
        raise InputError("%s: none of trajectory.tum, ape_per_pose.csv, scans.csv, map.pcd"
                         % run_dir)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir", nargs="?", help="run folder")
    parser.add_argument("--ref", help="reference TUM file (default RUN_DIR/ground_truth.tum)")
    parser.add_argument("--suite", help="suite folder holding ape_table.csv, or the CSV itself")
    parser.add_argument("--max_points", type=int, default=200000, help="map points drawn")
    args = parser.parse_args(argv)
    if bool(args.run_dir) == bool(args.suite):
        parser.error("give a run folder or --suite DIR")
    try:
        if args.suite:
            run_suite(args.suite)
        else:
            run_folder(args.run_dir, args.ref, max(1, args.max_points))
    except (InputError, OSError) as err:
        print("plot_run: error: %s" % err, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
