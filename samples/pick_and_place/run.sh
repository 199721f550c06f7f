#!/usr/bin/env bash
# The pick-and-place sample end to end: regenerate the known-answer demonstration, refit the fitted
# pick and place DS skills (fit_skills.sh), train every model, run every manifest, print a table of
# the outcomes. Usage: run.sh [OUTPUT_DIR] (default build/samples/...)
# SEGUE=path/to/segue overrides the binary; SEED=N trains with that seed instead of the manifests'.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
out=$(mkdir -p "${1:-$here/../../build/samples/pick_and_place}" && cd "${1:-$here/../../build/samples/pick_and_place}" && pwd)
seed_args=()
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED")
cd "$here"

"$segue" generate generated_diagonal.json --profile data/demo_single.csv -o "$out/generated_demo.csv" --quiet
if ! cmp -s "$out/generated_demo.csv" data/generated_demo.csv; then
  echo "run.sh: the regenerated demonstration differs from data/generated_demo.csv" >&2
  exit 1
fi

# skills/{pick,place}_ds_diffeo.json (teacher_fitted, student_fitted) are segue fit's output: refit them.
bash fit_skills.sh "$segue" "$out/fitted"

for model in teacher_diagonal teacher_diagonal_paper teacher_full teacher_baseline generated_diagonal \
             teacher_fitted; do
  "$segue" train "$model.json" -o "$out/$model.model.json" "${seed_args[@]}" --json > "$out/$model.train.json"
done

# manifest → model it runs with (the students reuse the teachers' models)
runs=(teacher_diagonal:teacher_diagonal teacher_diagonal_paper:teacher_diagonal_paper
      teacher_full:teacher_full teacher_baseline:teacher_baseline
      student_diagonal:teacher_diagonal generated_diagonal:generated_diagonal
      generated_student:generated_diagonal teacher_fitted:teacher_fitted
      student_fitted:teacher_fitted)
for pair in "${runs[@]}"; do
  manifest=${pair%%:*} model=${pair##*:}
  status=0
  "$segue" run "$manifest.json" --model "$out/$model.model.json" -o "$out/$manifest" --quiet || status=$?
  if [ "$status" -gt 1 ]; then
    echo "run.sh: segue run $manifest.json failed with exit code $status" >&2
    exit "$status"
  fi
done

python3 - "$out" "${runs[@]}" <<'PY'
import json, sys
out, runs = sys.argv[1], sys.argv[2:]
cols = ["pick_distance", "place_distance", "place_orientation_error_deg", "grasp_at_pick",
        "release_at_end", "weight_rmse_vs_teacher", "path_rmse_vs_demo"]
short = ["pick", "place", "ori_deg", "grasp", "release", "w_rmse", "path_rmse"]
print(f"{'manifest':<20} {'model':<20} " + " ".join(f"{s:>10}" for s in short) + "  train_s")
for pair in runs:
    manifest, model = pair.split(":")
    checks = json.load(open(f"{out}/{manifest}/metrics.json"))["checks"]
    train = json.load(open(f"{out}/{model}.train.json"))
    cells = []
    for c in cols:
        v = checks.get(c)
        if v is None or v["value"] is None:
            cells.append(f"{'-':>10}")
        else:
            mark = "" if v["bound"] is None else (" " if v["pass"] else "!")
            cells.append(f"{v['value']:>9.4g}{mark or ' '}")
    print(f"{manifest:<20} {model:<20} " + " ".join(cells) + f"  {train['train_seconds']:.2f}")
print("(! = the check has a bound and failed; values without a bound are reported only.)")
PY
