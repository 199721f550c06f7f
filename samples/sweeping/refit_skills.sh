#!/usr/bin/env bash
# Refits the 16 VMP skills of skills/ from the committed demonstrations with `segue fit` and compares
# each with the committed file byte for byte: skills/ is generated data, checked, not trusted. Each
# skill is fitted on subject 1's three demonstrations, on its own columns (its segment, its start
# held before and its goal after). Used by run.sh (step 2) and by the ctest test
# "sample sweeping: segue fit reproduces skills/".
# Usage: refit_skills.sh SEGUE OUTPUT_DIR   (the refitted files land in OUTPUT_DIR/skills)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: refit_skills.sh SEGUE OUTPUT_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
segue=$1
case $segue in /*) ;; */*) segue=$PWD/$segue ;; esac # relative to the caller's directory
out=$(mkdir -p "$2/skills" && cd "$2" && pwd)
cd "$here"

fit_config='{"dim": 3, "kernels": 30, "width": 0.035}'
fit_config_q='{"geometry": "unit_quaternion", "kernels": 30, "width": 0.035}'
status=0
for arm in left right; do
  if [ "$arm" = left ]; then skills="approach hold place retreat"; else skills="approach sweep place retreat"; fi
  for k in $skills; do
    demos=(data/subject1_${arm}_1.csv data/subject1_${arm}_2.csv data/subject1_${arm}_3.csv)
    "$segue" fit segue.vmp "${demos[@]}" --columns "${k}_x,${k}_y,${k}_z" --config "$fit_config" \
      -o "$out/skills/${arm}_${k}.json" > /dev/null
    "$segue" fit segue.vmp "${demos[@]}" --columns "${k}_qw,${k}_qx,${k}_qy,${k}_qz" \
      --config "$fit_config_q" -o "$out/skills/${arm}_${k}_orientation.json" > /dev/null
    for f in "${arm}_${k}.json" "${arm}_${k}_orientation.json"; do
      if ! cmp -s "skills/$f" "$out/skills/$f"; then
        echo "refit_skills.sh: the refitted skills/$f differs from the committed one ($out/skills/$f)" >&2
        status=1
      fi
    done
  done
done
# Every committed skill is one of the 16 refitted above (a stray file would go unchecked).
for f in skills/*.json; do
  if [ ! -f "$out/$f" ]; then
    echo "refit_skills.sh: $f is not produced by any fit of this script" >&2
    status=1
  fi
done
exit "$status"
