#!/usr/bin/env bash
# The sweeping sample with every VMP on its state phase (issue 19 item 5, docs/results.md "Bimanual
# sweeping"): trains and runs diagonal and full W per arm with the task-phase manifests
# (<arm>_<weights>.json, as run.sh) and the state-phase ones (<arm>_<weights>_state.json: every VMP;
# <arm>_<weights>_state_position.json: the position VMPs only; written by
# make_manifests.py), one after the other, and prints both transition measures for each
# (check_targets.py OUT state_phase).
# Usage: state_phase.sh [OUTPUT_DIR] [--check-stall]; SEGUE=path/to/segue, SEED=N as for run.sh.
# --check-stall: only the right arm's diagonal-W models (task phase, state phase, position VMPs on
# the state phase), then exit 1 unless the state phase reproduces subject 2 about as well as the task
# phase (check_targets.py OUT state_stall: a stalled skill did not).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=$here/../../build/samples/sweeping_state
check_stall=0
for a in "$@"; do
  if [ "$a" = --check-stall ]; then check_stall=1; else dir=$a; fi
done
out=$(mkdir -p "$dir" && cd "$dir" && pwd)
segue=${SEGUE:-$here/../../build/hosts/segue/segue}
seed_args=()
[ -n "${SEED:-}" ] && seed_args=(--seed "$SEED")
cd "$here"
python3 make_manifests.py --check
manifests=()
for arm in left right; do manifests+=("${arm}"_{diagonal,full}{,_state,_state_position}); done
[ "$check_stall" = 1 ] && manifests=(right_diagonal{,_state,_state_position})
for m in "${manifests[@]}"; do
  "$segue" train "$m.json" -o "$out/$m.model.json" "${seed_args[@]}" --json > "$out/$m.train.json"
  status=0
  "$segue" run "$m.json" --model "$out/$m.model.json" -o "$out/$m" --quiet || status=$?
  if [ "$status" -gt 1 ]; then
    echo "state_phase.sh: segue run $m.json failed with exit code $status" >&2
    exit "$status"
  fi
done
if [ "$check_stall" = 1 ]; then
  exec python3 check_targets.py "$out" state_stall
fi
python3 check_targets.py "$out" state_phase
