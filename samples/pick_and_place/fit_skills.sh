#!/usr/bin/env bash
# Fits the pick and place DS skills of teacher_fitted.json / student_fitted.json from the reference
# demonstrations with `segue fit`, and compares every output with the committed file byte for byte:
# data/segments/ and skills/{pick,place}_ds_diffeo.json are generated data, checked, not trusted.
#   1. segment_demos.py cuts data/demo_single.csv and data/demo0..7.csv into pick and place segments by
#      the gripper's state (its docstring: the rule), wrist positions relative to each segment's goal;
#   2. `segue fit segue.ds_diffeo` on demo_single's pick segment, and on its place segment (the
#      demonstration the teacher is trained on; docs/results.md, "fitted skills", compares ds_lpv and
#      the fits on every demonstration's segments).
# Used by run.sh and by the ctest test "sample pick_and_place: segue fit reproduces the fitted skills".
# Usage: fit_skills.sh SEGUE OUTPUT_DIR   (OUTPUT_DIR/segments, OUTPUT_DIR/skills; PYTHON overrides python3)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: fit_skills.sh SEGUE OUTPUT_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
segue=$1
case $segue in /*) ;; */*) segue=$PWD/$segue ;; esac # relative to the caller's directory
out=$(mkdir -p "$2/skills" && cd "$2" && pwd)
python=${PYTHON:-python3}
cd "$here"

status=0
shopt -s nullglob
"$python" segment_demos.py "$out/segments"
for f in data/segments/* "$out"/segments/*; do
  name=$(basename "$f")
  if ! cmp -s "data/segments/$name" "$out/segments/$name"; then
    echo "fit_skills.sh: the segment $name differs from the committed data/segments/$name ($out/segments)" >&2
    status=1
  fi
done

# fit_version 1: the ds_diffeo fit these files were made with (docs/skills.md, segue.ds_diffeo).
for skill in pick place; do
  "$segue" fit segue.ds_diffeo "$out/segments/${skill}_demo_single.csv" --config '{"dim": 2, "fit_version": 1}' \
    -o "$out/skills/${skill}_ds_diffeo.json" > "$out/skills/${skill}_ds_diffeo.log"
  if ! cmp -s "skills/${skill}_ds_diffeo.json" "$out/skills/${skill}_ds_diffeo.json"; then
    echo "fit_skills.sh: the refitted skills/${skill}_ds_diffeo.json differs from the committed one ($out/skills)" >&2
    status=1
  fi
done
exit "$status"
