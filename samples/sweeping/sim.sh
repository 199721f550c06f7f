#!/usr/bin/env bash
# The sweeping sample's right arm in MuJoCo (docs/simulation.md "The sweeping sample in simulation",
# docs/results.md "Sweeping in simulation"): for training seeds 0..4, train right_diagonal, right_full
# and right_baseline (the per-phase fit) as in the kinematic sample, run sim_right_<W>.json with them
# in segue-sim, and the manual sequence once (--manual: no model, deterministic); print one row per
# run: the fraction of the 12 boxes inside the tray (success: >= 0.8), the boxes moved at all, the
# brush's lowest point during the stroke, the real-time factor.
# (brush_low_m: from the measured hand pose, phases 0.2-0.6; the table top is at -0.175 m.)
# Usage: sim.sh [OUTPUT_DIR] (default build/samples/sweeping_sim). SEEDS="0 1 2 3 4" overrides,
# WEIGHTS="diagonal full baseline" too. SEGUE / SEGUE_SIM override the binaries.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
sim=${SEGUE_SIM:-$here/../../build/hosts/segue-sim/segue-sim}
default_out=$here/../../build/samples/sweeping_sim
out=$(mkdir -p "${1:-$default_out}" && cd "${1:-$default_out}" && pwd)
seeds=${SEEDS:-0 1 2 3 4}
weights=${WEIGHTS:-diagonal full baseline}
cd "$here"
# The committed scene must be the one the demonstrations give (make_sim_manifests.py).
/usr/bin/python3 make_sim_manifests.py --check
runs=()
run_sim() { # manifest output [args...]: exit codes 0 and 1 are outcomes, others are errors
  local manifest=$1 dir=$2
  shift 2
  local status=0
  "$sim" "$manifest" -o "$out/$dir" --quiet --no-frames "$@" || status=$?
  if [ "$status" -gt 1 ]; then
    echo "sim.sh: segue-sim $manifest ($dir) failed with exit code $status" >&2
    exit "$status"
  fi
  runs+=("$dir")
}
for seed in $seeds; do
  for w in $weights; do
    "$segue" train "right_$w.json" -o "$out/right_$w.seed$seed.model.json" --seed "$seed" --quiet 2> /dev/null
    run_sim "sim_right_$w.json" "$w.seed$seed" --model "$out/right_$w.seed$seed.model.json"
  done
done
run_sim sim_right_diagonal.json manual --manual
/usr/bin/python3 - "$out" "${runs[@]}" <<'PY'
import csv, json, math, sys
import numpy as np
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, ".")
from make_sim_manifests import rotation
out, runs = sys.argv[1], sys.argv[2:]


def brush_lowest(run, manifest):
    """The brush's lowest point [m] during the stroke (phases 0.2-0.6), from the measured hand pose."""
    tool = json.load(open(manifest))["simulation"]["robot"]["tools"][0]
    centre, axes, half = np.array(tool["position"]), rotation(*tool["quaternion"]), np.array(tool["size"])
    corners = [centre + axes @ (half * np.array([1, a, b])) for a in (-1, 1) for b in (-1, 1)]
    lowest = math.inf
    for row in csv.DictReader(open(f"{out}/{run}/trajectory.csv")):
        if 0.2 < float(row["phase"]) < 0.6:
            p = np.array([float(row[f"hand.position[{i}]"]) for i in range(3)])
            m = rotation(*[float(row[f"hand.orientation[{i}]"]) for i in range(4)])
            lowest = min(lowest, min((p + m @ c)[2] for c in corners))
    return lowest


print(f"{'run':<16} {'in_tray':>7} {'moved':>5} {'path_rmse_cm':>12} {'brush_low_m':>11} {'success':>8} {'rtf':>6}")
ok = {}
for r in runs:
    m = json.load(open(f"{out}/{r}/metrics.json"))
    c = m["checks"]["boxes_in_container"]
    objects = m["simulation"]["objects"]
    moved = sum(1 for o in objects.values()
                if math.dist(o["initial_position"], o["final_position"]) > 0.01)
    rmse = [m["checks"][f"path_rmse_demo{d}"]["value"] for d in (1, 2, 3)]
    manifest = "sim_right_diagonal.json" if r == "manual" else f"sim_right_{r.split('.')[0]}.json"
    ok.setdefault(r.split(".")[0], []).append(c["pass"])
    print(f"{r:<16} {c['value']:>7.3f} {moved:>5} {100 * min(rmse):>5.2f}-{100 * max(rmse):<6.2f} "
          f"{brush_lowest(r, manifest):>11.4f} {str(c['pass']):>8} {m['simulation']['real_time_factor']:>6.1f}")
for k, v in ok.items():
    print(f"{k}: {sum(v)} of {len(v)} runs succeed (>= 80 % of the boxes in the tray)")
PY
