#!/usr/bin/env bash
# The floor sample (docs/results.md, "A floor the wrist slides along"): the pick-and-place known-answer
# task with a floor y ≥ −6 under the place goal. The demonstration is generated with the floor in the
# executor (the wrist slides along it to x = 0); the model is trained with the floor in the training
# problem (floor_diagonal.json: the bounded blend QP and its backward pass) and without it
# (floor_unbounded.json: the closed form); both run with the floor in the executor (floor_diagonal.json).
# Metrics over the demonstration's contact segment (its rows on the floor): the wrist path's RMSE
# against the demonstration and the skill weights' RMSE against the generating profile; the whole
# run's weight RMSE; the deepest floor violation.
# Usage: floor.sh [OUTPUT_DIR] (default build/samples/floor); SEEDS="0 1 2 3 4" (default) picks the
# training seeds; CHECK=1 exits 1 unless every seed keeps the floor (≤ 1e-3) and, over the seeds,
# the unbounded model's contact path RMSE exceeds the bounded one's by more than the seed spread.
# SEGUE=path/to/segue overrides the binary.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
out=$(mkdir -p "${1:-$here/../../build/samples/floor}" && cd "${1:-$here/../../build/samples/floor}" && pwd)
seeds=${SEEDS:-0 1 2 3 4}
cd "$here"

"$segue" generate floor_diagonal.json --profile data/demo_single.csv -o "$out/floor_demo.csv" --quiet
if ! cmp -s "$out/floor_demo.csv" data/floor_demo.csv; then
  echo "floor.sh: the regenerated demonstration differs from data/floor_demo.csv" >&2
  exit 1
fi

for seed in $seeds; do
  for model in floor_diagonal floor_unbounded; do
    "$segue" train "$model.json" -o "$out/$model.$seed.model.json" --seed "$seed" --json \
      > "$out/$model.$seed.train.json"
    status=0
    "$segue" run floor_diagonal.json --model "$out/$model.$seed.model.json" \
      -o "$out/run_$model.$seed" --quiet || status=$?
    if [ "$status" -gt 1 ]; then
      echo "floor.sh: segue run with $model (seed $seed) failed with exit code $status" >&2
      exit "$status"
    fi
  done
done

/usr/bin/python3 - "$out" data/floor_demo.csv "${CHECK:-0}" $seeds <<'PY'
import csv, json, math, sys
out, demo_file, check, seeds = sys.argv[1], sys.argv[2], sys.argv[3] == "1", sys.argv[4:]
floor = -6.0
skills = ["pick", "place", "close", "open"]
demo = list(csv.DictReader(open(demo_file)))
contact = [i for i, r in enumerate(demo) if float(r["y"]) <= floor + 1e-3]

def metrics(model, seed):
    run = list(csv.DictReader(open(f"{out}/run_{model}.{seed}/trajectory.csv")))
    path = w = 0.0
    for i in contact:
        d, r = demo[i], run[i]
        path += (float(r["wrist.position[0]"]) - float(d["x"])) ** 2 + \
                (float(r["wrist.position[1]"]) - float(d["y"])) ** 2
        w += sum((float(r[f"w_{k}"]) - float(d[f"w_{k}"])) ** 2 for k in skills) / len(skills)
    checks = json.load(open(f"{out}/run_{model}.{seed}/metrics.json"))["checks"]
    train = json.load(open(f"{out}/{model}.{seed}.train.json"))
    return {"contact_path_rmse": math.sqrt(path / len(contact)),
            "contact_weight_rmse": math.sqrt(w / len(contact)),
            "weight_rmse": checks["weight_rmse_vs_teacher"]["value"],
            "path_rmse": checks["path_rmse_vs_demo"]["value"],
            "place_distance": checks["place_distance"]["value"],
            "violation": max(0.0, max(floor - float(r["wrist.position[1]"]) for r in run)),
            "train_s": train["train_seconds"]}

models = ["floor_diagonal", "floor_unbounded"]
names = {"floor_diagonal": "with the bound", "floor_unbounded": "without the bound"}
keys = ["contact_path_rmse", "contact_weight_rmse", "weight_rmse", "path_rmse", "place_distance",
        "violation", "train_s"]
table = {m: {s: metrics(m, s) for s in seeds} for m in models}
print(f"contact segment: {len(contact)} of {len(demo)} demonstration rows (y ≤ {floor} + 1e-3)")
print("| training problem | seed | " + " | ".join(keys) + " |")
print("|---|---|" + "---|" * len(keys))
for m in models:
    for s in seeds:
        print(f"| {names[m]} | {s} | " + " | ".join(f"{table[m][s][k]:.4g}" for k in keys) + " |")
summary = {}
for m in models:
    for k in ["contact_path_rmse", "contact_weight_rmse", "weight_rmse"]:
        v = [table[m][s][k] for s in seeds]
        summary[(m, k)] = (sum(v) / len(v), max(v) - min(v))
print()
print("| metric | with the bound: mean (spread) | without: mean (spread) | difference − larger spread |")
print("|---|---|---|---|")
ok = True
for k in ["contact_path_rmse", "contact_weight_rmse", "weight_rmse"]:
    (a, sa), (b, sb) = summary[("floor_diagonal", k)], summary[("floor_unbounded", k)]
    margin = (b - a) - max(sa, sb)
    print(f"| {k} | {a:.4g} ({sa:.2g}) | {b:.4g} ({sb:.2g}) | {margin:.4g} |")
    if k == "contact_path_rmse" and margin <= 0:
        ok = False
violation = max(table[m][s]["violation"] for m in models for s in seeds)
print(f"\ndeepest floor violation over every run: {violation:.3g}")
if check and (not ok or violation > 1e-3):
    print("floor.sh: the bound did not earn its place (see the tables)", file=sys.stderr)
    sys.exit(1)
PY
