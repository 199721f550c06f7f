#!/usr/bin/env bash
# The tables of docs/skills.md, "Non-monotone shapes (issue 19)": the share of velocities that
# increase the best-fit quadratic Lyapunov function per generated shape, and every skill (ds_linear,
# ds_lpv, ds_diffeo, vmp, dmp) on every shape (spatial and timed error, convergence from 20 random
# starts, fit time), on seed 1001 (no fit was tuned on it), plus the fit time of a 2-D shape with
# 7 x 1000 samples. Usage: tools/skills_shapes_report.sh [BUILD_DIR] [SEED]   (≈ 3 minutes)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
seed=${2:-1001}
cmake --build "$build" --target skills_report segue_ds_diffeo segue_ds_lpv segue_vmp segue_dmp \
  segue_ds_linear > /dev/null
report=$build/tests/skills/skills_report
"$report" --seed "$seed" --only lyapunov
echo
"$report" --seed "$seed" --only shapes
echo
for shape in hook spiral_in; do
  "$report" --seed "$seed" --only shapes --skills ds_diffeo --shape "$shape" --demos 7 --samples 1000 |
    tail -n 1
done
