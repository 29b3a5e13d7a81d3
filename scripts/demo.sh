#!/usr/bin/env bash
# The built-in demo: installs the dependencies if needed, builds ealio (Release), simulates the
# short demo sequence, runs the odometry on it in full mode, evaluates the trajectory against
# the simulator's ground truth and plots the run.
#   scripts/demo.sh [OUT_DIR]      (default: runs/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh

out=${1:-runs/demo}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target ealio_sim ealio_run ealio_eval

mkdir -p "$out"
echo "== simulating the demo sequence (20 s, Livox Avia + BMI088) into $out/data"
build/apps/ealio_sim --suite default --sequence demo --out "$out/data"
echo "== running ealio (mode full) into $out/run"
build/apps/ealio_run --bag "$out/data/sequence.bag" --config config/sim_avia.yaml \
  --out "$out/run" --mode full
echo "== APE against the ground truth (origin alignment)"
build/apps/ealio_eval --est "$out/run/trajectory.tum" --ref "$out/data/ground_truth.tum" \
  --align origin --delta 0.5 --out "$out/run"
echo "== plots"
/usr/bin/python3 scripts/plot_run.py "$out/run" --ref "$out/data/ground_truth.tum"
echo "demo: outputs in $out/run (trajectory.tum, map.pcd, scans.csv, summary.json, ape.json, *.png)"
