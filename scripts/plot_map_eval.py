#!/usr/bin/python3
"""Plots of ealio_map_eval's output folder: map accuracy against the true surfaces.

    plot_map_eval.py DIR [--max_points 200000] [--vmax 0.3]
reads
    DIR/map_distance.pcd   the map points, intensity = distance to the nearest true surface (m),
                           time = when the point entered the map (ealio_map_eval --write_points)
    DIR/map_eval.json      the figures, per insertion-time bin (optional: the second plot)
and writes
    DIR/map_distance_top.png   the map from above, coloured by distance (0 .. --vmax m), the
                               points beyond --vmax drawn last, so ghosts stay visible
    DIR/map_ghosts_time.png    per insertion-time bin: the fraction of points beyond the near
                               and far thresholds, gated scans marked

Needs Debian's python3-numpy and python3-matplotlib; without them it prints a "skipped" line
and exits 0, like plot_run.py (whose PCD reader it uses).
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_run import InputError, np, plt, read_pcd  # noqa: E402  (exits 0 without numpy)


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("plot_map_eval: wrote %s" % path)


def plot_distance_top(out_path, cloud, max_points, vmax):
    """The map from above, coloured by distance; the farthest points on top."""
    xyz = np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1).astype(float)
    dist = cloud["intensity"].astype(float)
    keep = np.all(np.isfinite(xyz), axis=1) & np.isfinite(dist)
    xyz, dist = xyz[keep], dist[keep]
    if xyz.shape[0] > max_points:  # a fixed stride keeps the picture deterministic
        stride = int(np.ceil(xyz.shape[0] / max_points))
        xyz, dist = xyz[::stride], dist[::stride]
    order = np.argsort(dist, kind="stable")
    fig, ax = plt.subplots(figsize=(8, 7))
    if xyz.shape[0]:
        sc = ax.scatter(xyz[order, 0], xyz[order, 1], c=dist[order], s=0.5, cmap="inferno_r",
                        vmin=0.0, vmax=vmax, linewidths=0)
        fig.colorbar(sc, ax=ax, label="distance to the true surface (m)")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    beyond = float(np.mean(dist > vmax)) if dist.size else 0.0
    ax.set_title("map, top view: %d points, %.2f %% beyond %.2f m"
                 % (xyz.shape[0], 100.0 * beyond, vmax))
    _save(fig, out_path)


def plot_ghosts_time(out_path, result):
    """Fraction of points beyond near / far per insertion-time bin; gated scans marked."""
    bins = result.get("bins", [])
    if not bins:
        return False
    t0 = bins[0]["t_begin"]
    t = np.array([0.5 * (b["t_begin"] + b["t_end"]) - t0 for b in bins])
    near = np.array([b["stats"]["beyond_near"] for b in bins])
    far = np.array([b["stats"]["beyond_far"] for b in bins])
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.9 * float(result.get("bin_seconds", 1.0))
    ax.bar(t, 100.0 * near, width=width, color="tab:orange",
           label="beyond %.2f m" % result.get("near", 0.1))
    ax.bar(t, 100.0 * far, width=width, color="tab:red",
           label="beyond %.2f m" % result.get("far", 0.3))
    gated = [s["time"] - t0 for b in bins for s in b.get("scans", []) if s.get("gated")]
    if gated:
        ax.plot(gated, np.zeros(len(gated)), "k|", ms=12, label="gated scan")
    ax.set_xlabel("insertion time (s from the first map point)")
    ax.set_ylabel("map points (%)")
    ax.set_title("map points off the true surfaces, by the time they were inserted")
    ax.legend(loc="best")
    _save(fig, out_path)
    return True


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir", help="ealio_map_eval output folder")
    parser.add_argument("--max_points", type=int, default=200000, help="map points drawn")
    parser.add_argument("--vmax", type=float, default=0.3, help="top of the colour scale, m")
    args = parser.parse_args(argv)
    try:
        pcd = os.path.join(args.dir, "map_distance.pcd")
        if not os.path.isfile(pcd):
            raise InputError("%s does not exist (run ealio_map_eval --write_points)" % pcd)
        plot_distance_top(os.path.join(args.dir, "map_distance_top.png"), read_pcd(pcd),
                          max(1, args.max_points), max(args.vmax, 1e-6))
        js = os.path.join(args.dir, "map_eval.json")
        if os.path.isfile(js):
            with open(js) as f:
                try:
                    result = json.load(f)
                except ValueError as err:
                    raise InputError("%s: not JSON (%s)" % (js, err))
            plot_ghosts_time(os.path.join(args.dir, "map_ghosts_time.png"), result)
    except (InputError, OSError, KeyError, ValueError) as err:
        print("plot_map_eval: error: %s" % err, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
