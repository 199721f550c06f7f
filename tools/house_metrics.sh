#!/usr/bin/env bash
# Measures of the code's shape, for before/after comparisons of a refactor (docs/house.md):
#   - lines of C/C++ per module (sdk/src/<library>, sdk/include, plugins/<plugin>, hosts/<host>, tests),
#     counted by `wc -l` over *.c, *.cpp, *.h, *.hpp (comments and blank lines included);
#   - functions (and lambdas) longer than 100 lines, from Universal Ctags' start and end lines;
#   - how many non-test, non-doc files a new check type touches today, estimated as the files outside
#     tests/, docs/ and samples/ that spell an existing check type's name ("velocity_dips");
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
echo "## Files (outside tests/, docs/, samples/) that name a check type (velocity_dips)"
git grep -l 'velocity_dips' -- . ':!tests' ':!docs' ':!samples' | sed 's/^/        /'
echo "        $(git grep -l 'velocity_dips' -- . ':!tests' ':!docs' ':!samples' | wc -l) files"

echo
echo "## Repeated code (the pair count of duplicates, per folder)"
for d in sdk plugins hosts; do
  printf '%s: %s\n' "$d" "$(duplicates --repo "$d" --most 1 --seconds 120 | head -1)"
done
