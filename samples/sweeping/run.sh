#!/usr/bin/env bash
# The bimanual sweeping sample end to end (README.md of this folder): regenerate the demonstrations
# (when the generator is built) and refit the 16 VMP skills on subject 1, both compared with the
# committed files; train diagonal, full and baseline W per arm on subject 2; run, report
# (OUT/<manifest>/report.html) and time every model; print a table.
# Usage: run.sh [OUTPUT_DIR] [--check]
#   --check: exit 1 unless full W's path RMSE is at most half the diagonal's on every subject-2
#            demonstration, for both arms (check_targets.py; the transitions target is checked by
#            `check_targets.py OUT transitions`, a known miss: docs/results.md).
# SEGUE=path/to/segue and GENERATOR=path/to/sweeping_generate_demos override the binaries;
# SEED=N trains with that seed instead of the manifests' (0).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
check=0
args=()
for a in "$@"; do
  if [ "$a" = --check ]; then check=1; else args+=("$a"); fi
done
default_out=$here/../../build/samples/sweeping
out=$(mkdir -p "${args[0]:-$default_out}" && cd "${args[0]:-$default_out}" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
generator=${GENERATOR:-$(dirname "$(dirname "$(dirname "$segue")")")/samples/sweeping/sweeping_generate_demos}
seed_args=()
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED")
cd "$here"

# 1. Demonstrations: the generator must reproduce data/ byte for byte.
if [ -x "$generator" ]; then
  "$generator" ../robots/atlas_v3_no_head.urdf "$out/data"
  for f in data/*.csv data/transitions.json; do
    if ! cmp -s "$f" "$out/$f"; then
      echo "run.sh: the regenerated $f differs from the committed one" >&2
      exit 1
    fi
  done
else
  echo "run.sh: $generator not built, the demonstrations are not regenerated" >&2
fi

# 2. Skills: the 16 VMP skills refitted and compared with the committed skills/ (refit_skills.sh,
#    also a ctest test of its own).
bash "$here/refit_skills.sh" "$segue" "$out"
# The manifests embed the committed skills' learned configs.
python3 make_manifests.py --check

# 3. Train, run and time every model.
manifests=(left_diagonal left_full left_baseline right_diagonal right_full right_baseline)
for m in "${manifests[@]}"; do
  "$segue" train "$m.json" -o "$out/$m.model.json" "${seed_args[@]}" --json > "$out/$m.train.json"
  status=0
  "$segue" run "$m.json" --model "$out/$m.model.json" -o "$out/$m" --quiet || status=$?
  if [ "$status" -gt 1 ]; then
    echo "run.sh: segue run $m.json failed with exit code $status" >&2
    exit "$status"
  fi
  "$segue" report "$out/$m" --model "$out/$m.model.json" --quiet
  "$segue" bench "$m.json" --model "$out/$m.model.json" --steps 8000 --json > "$out/$m.bench.json"
done

python3 check_targets.py "$out" table
if [ "$check" = 1 ]; then
  python3 check_targets.py "$out" reproduction
fi
