#!/usr/bin/env bash
# Measures of the code's shape, for before/after comparisons of a refactor (docs/house.md):
#   - lines of C/C++ per module (sdk/src/<library>, sdk/include, plugins/<plugin>, hosts/<host>, tests),
#     counted by `wc -l` over *.c, *.cpp, *.h, *.hpp (comments and blank lines included);
#   - functions (and lambdas) longer than 100 lines, from Universal Ctags' start and end lines;
#   - how many source files a new check type must be added to besides its own unit: the files under
#     sdk/, hosts/, plugins/ and cmake/ that spell 8 or more of the 10 check types' names;
#   - the pairs of repeated code that the `duplicates` command finds in sdk/, plugins/ and hosts/.
# Usage: tools/house_metrics.sh [REPO_DIR]   (default: this checkout)
set -euo pipefail
repo=$(cd "${1:-$(dirname "$0")/..}" && pwd)
cd "$repo"
sources() { git ls-files -- "$@" | grep -E '\.(c|cpp|h|hpp)$' || true; }
count() { local files; files=$(sources "$@"); [ -z "$files" ] && echo 0 || echo "$files" | xargs cat | wc -l; }

echo "## Lines of C/C++ per module (wc -l)"
for d in sdk/include sdk/src/* plugins/* hosts/* tests; do
  [ -d "$d" ] || continue
  printf '%6d  %s\n' "$(count "$d")" "$d"
done

echo
echo "## Functions over 100 lines (Universal Ctags)"
sources sdk plugins hosts tests samples |
  xargs ctags -x --_xformat="%{end} %n %F %N" --kinds-c++=f --kinds-c=f 2>/dev/null |
  awk '$1 != "" && $1 - $2 + 1 > 100 { printf "%6d  %s:%d %s\n", $1 - $2 + 1, $3, $2, $4 }' |
  sort -rn || true

echo
echo "## Files a new check type must be added to (outside tests/, docs/, samples/, tools/)"
echo "   (files that spell 8 or more of the 10 check types' names, the unit of a new type not counted)"
types="min_distance final_distance grasp_window final_within weight_rmse path_rmse tilt_duration mean_squared_jerk velocity_dips transitions"
listing=0
for f in $(git ls-files -- sdk hosts plugins cmake CMakeLists.txt); do
  n=0
  for t in $types; do grep -q "$t" "$f" && n=$((n + 1)); done
  if [ "$n" -ge 8 ]; then printf '        %s (%d names)\n' "$f" "$n"; listing=$((listing + 1)); fi
done
echo "        $listing files"

echo
echo "## Repeated code (the pair count of duplicates, per folder)"
for d in sdk plugins hosts; do
  printf '%s: %s\n' "$d" "$(duplicates --repo "$d" --most 1 --seconds 120 | head -1)"
done
