#!/usr/bin/env bash
# The pouring sample end to end (docs/results.md, "Pouring"): regenerate the 7 demonstrations (the
# operator's scripts of make_setups.py through the WAM's inverse kinematics, script_demos) and
# compare them with data/, train diagonal, full (coupling: groups), full (coupling: all, the paper's)
# and phase-table W, run each on the 7 demonstrated set-ups, the swapped one and 5 new ones, run the
# manual sequence (no blending) on the same set-ups, and print a table.
# Usage: run.sh [OUTPUT_DIR]; SEGUE=path/to/segue and GENERATOR=path/to/pouring_script_demos
# override the binaries, SEED=N trains with that seed. DEMOS=replayed runs everything on the previous
# demonstrations instead (replayed/: made by the task's own skills with `segue generate`; the old
# numbers of docs/results.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
generator=${GENERATOR:-$here/../../build/samples/pouring/pouring_script_demos}
out=$(mkdir -p "${1:-$here/../../build/samples/pouring}" && cd "${1:-$here/../../build/samples/pouring}" && pwd)
seed_args=()
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED")
demos=${DEMOS:-scripted}
case "$demos" in
  scripted) cd "$here" ;;
  replayed) cd "$here/replayed" ;;
  *) echo "run.sh: DEMOS must be scripted or replayed, not '$demos'" >&2; exit 2 ;;
esac

for k in 0 1 2 3 4 5 6; do
  if [ "$demos" = scripted ]; then
    if ! "$generator" robots/wam_hand.json "scripts/demo_$k.json" "$out/demo_$k.csv" 2> "$out/demo_$k.log"; then
      cat "$out/demo_$k.log" >&2
      exit 1
    fi
  else
    "$segue" generate pouring_diagonal.json --variables "setups/demo_$k.json" \
      --profile "profiles/demo_$k.csv" -o "$out/demo_$k.csv" --quiet
  fi
  if ! cmp -s "$out/demo_$k.csv" "data/demo_$k.csv"; then
    echo "run.sh: the regenerated demonstration $k differs from $demos data/demo_$k.csv" >&2
    exit 1
  fi
done

setups=(demo_0 demo_1 demo_2 demo_3 demo_4 demo_5 demo_6 swapped new_0 new_1 new_2 new_3 new_4)
run() { # manifest-or-manual setup outdir [model]
  local status=0
  if [ "$1" = manual ]; then
    "$segue" run pouring_diagonal.json --manual --variables "setups/$2.json" -o "$3" --quiet || status=$?
  else
    "$segue" run "pouring_$1.json" --model "$4" --variables "setups/$2.json" -o "$3" --quiet || status=$?
  fi
  if [ "$status" -gt 1 ]; then
    echo "run.sh: segue run ($1, $2) failed with exit code $status" >&2
    exit "$status"
  fi
}
for weights in diagonal full full_all baseline; do
  "$segue" train "pouring_$weights.json" -o "$out/$weights.model.json" "${seed_args[@]}" --json \
    > "$out/$weights.train.json"
  for s in "${setups[@]}"; do run "$weights" "$s" "$out/$weights/$s" "$out/$weights.model.json"; done
done
for s in "${setups[@]}"; do run manual "$s" "$out/manual/$s"; done
"$segue" bench pouring_diagonal.json --model "$out/diagonal.model.json" --json > "$out/diagonal.bench.json"
"$segue" bench pouring_full.json --model "$out/full.model.json" --json > "$out/full.bench.json"

python3 - "$out" "${setups[@]}" <<'PY'
import json, sys
out, setups = sys.argv[1], sys.argv[2:]
checks = ["hand_open_at_grasp", "hand_closed_at_grasp", "pour_tilt_seconds", "bottle_returned",
          "rest_position", "rest_orientation_deg"]
groups = {"demos (7)": setups[:7], "swapped": ["swapped"], "new (5)": setups[8:]}
def metrics(mode, s):
    return json.load(open(f"{out}/{mode}/{s}/metrics.json"))["checks"]
print(f"{'weights':<9} {'set-ups':<10} " + " ".join(f"{c[:13]:>13}" for c in checks) +
      f" {'all':>5} {'path_rmse':>9} {'jerk':>9} {'dips':>5}")
for mode in ("diagonal", "full", "full_all", "baseline", "manual"):
    for name, group in groups.items():
        ms = [metrics(mode, s) for s in group]
        cells = [f"{sum(m[c]['pass'] for m in ms)}/{len(ms)}" for c in checks]
        ok = sum(all(m[c]["pass"] for c in checks) for m in ms)
        mean = lambda c: sum((m[c]["value"] if m[c]["value"] is not None else float("nan")) for m in ms) / len(ms)
        print(f"{mode:<9} {name:<10} " + " ".join(f"{c:>13}" for c in cells) +
              f" {ok:>2}/{len(ms):<2} {mean('path_rmse_vs_demo'):>9.4f} {mean('mean_squared_jerk'):>9.1f}"
              f" {mean('velocity_dips'):>5.1f}")
jerk = lambda mode: sum(metrics(mode, s)["mean_squared_jerk"]["value"] for s in setups) / len(setups)
for mode in ("diagonal", "full", "full_all", "baseline"):
    train = json.load(open(f"{out}/{mode}.train.json"))
    print(f"{mode}: training {train['train_seconds']:.2f} s ({train['epochs']} epochs); "
          f"mean squared jerk {jerk('manual') / jerk(mode):.0f}x lower than the manual sequence")
for mode in ("diagonal", "full"):
    bench = json.load(open(f"{out}/{mode}.bench.json"))
    print(f"{mode}: control step median {bench['step_us_median']} us (p99 {bench['step_us_p99']} us, {bench['allocations_per_step']} allocations per step)")
short = {"hand_open_at_grasp": "open", "hand_closed_at_grasp": "closed", "pour_tilt_seconds": "tilt",
         "bottle_returned": "returned", "rest_position": "rest", "rest_orientation_deg": "rest_deg"}
print("per set-up: the checks failed (ok: none), the pour tilt held [s], the path RMSE vs the demonstration [cm]")
modes = ("diagonal", "full", "full_all", "baseline", "manual")
print(f"{'set-up':<8} " + " ".join(f"{m:<26}" for m in modes))
for s in setups:
    cells = []
    for mode in modes:
        m = metrics(mode, s)
        failed = ",".join(short[c] for c in checks if not m[c]["pass"]) or "ok"
        tilt = m["pour_tilt_seconds"]["value"]
        cells.append(f"{failed} {tilt if tilt is not None else float('nan'):.2f}s "
                     f"{100 * m['path_rmse_vs_demo']['value']:.1f}")
    print(f"{s:<8} " + " ".join(f"{c:<26}" for c in cells))
print("(path_rmse: tool position vs the set-up's demonstration; for swapped/new set-ups it is against"
      " demonstration 0 and only indicative)")
PY
