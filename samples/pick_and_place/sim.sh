#!/usr/bin/env bash
# The pick-and-place sample in MuJoCo (docs/simulation.md, docs/results.md "in simulation"): for
# training seeds 0..4, train the known-answer (generated_diagonal) and the reference
# (teacher_diagonal) models, run sim_generated.json and sim_teacher.json with them in segue-sim,
# and print one row per run: the box's distance to the place goal, off the tables in between,
# never dropped, held, the largest contact force on the box, success (the issue's: the first three checks;
# box_contact_force is reported beside it), real-time factor.
# Usage: sim.sh [OUTPUT_DIR] (default build/samples/pick_and_place_sim). SEEDS="0 1 2 3 4" overrides.
# SEGUE / SEGUE_SIM override the binaries.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
sim=${SEGUE_SIM:-$here/../../build/hosts/segue-sim/segue-sim}
out=$(mkdir -p "${1:-$here/../../build/samples/pick_and_place_sim}" && cd "${1:-$here/../../build/samples/pick_and_place_sim}" && pwd)
seeds=${SEEDS:-0 1 2 3 4}
cd "$here"
runs=()
for seed in $seeds; do
  for pair in generated_diagonal:sim_generated teacher_diagonal:sim_teacher; do
    model=${pair%%:*} manifest=${pair##*:}
    "$segue" train "$model.json" -o "$out/$model.seed$seed.model.json" --seed "$seed" --quiet 2> /dev/null
    status=0
    "$sim" "$manifest.json" --model "$out/$model.seed$seed.model.json" -o "$out/$manifest.seed$seed" --quiet || status=$?
    if [ "$status" -gt 1 ]; then
      echo "sim.sh: segue-sim $manifest.json (seed $seed) failed with exit code $status" >&2
      exit "$status"
    fi
    runs+=("$manifest.seed$seed")
  done
done
/usr/bin/python3 - "$out" "${runs[@]}" <<'PY'
import json, sys
out, runs = sys.argv[1], sys.argv[2:]
print(f"{'run':<22} {'box_to_goal_cm':>14} {'off_tables_s':>12} {'max_fall_s':>10} {'held_s':>7} {'force_N':>8} {'success':>8} {'rtf':>6}")
ok = {}
for r in runs:
    m = json.load(open(f"{out}/{r}/metrics.json"))
    c = m["checks"]
    success = all(c[k]["pass"] for k in ("box_at_place", "box_off_the_tables", "box_never_dropped"))
    ok.setdefault(r.split(".")[0], []).append(success)
    print(f"{r:<22} {100 * c['box_at_place']['value']:>14.2f} {c['box_off_the_tables']['value']:>12.3f} "
          f"{c['box_never_dropped']['value']:>10.3f} {m['simulation']['objects']['box']['held_seconds']:>7.3f} {c['box_contact_force']['value']:>8.1f} "
          f"{str(success):>8} {m['simulation']['real_time_factor']:>6.1f}")
for k, v in ok.items():
    print(f"{k}: {sum(v)} of {len(v)} seeds succeed")
PY
