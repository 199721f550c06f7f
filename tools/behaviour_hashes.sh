#!/usr/bin/env bash
# Behaviour fingerprint of the whole project: runs the three samples end to end and the catalogue of
# malformed inputs, and prints one "sha256  name" line per output that must not change in a
# behaviour-preserving refactor (model files, metrics.json, trajectory.csv, regenerated
# demonstrations and fitted skills, every catalogue error message, every CLI error message of
# tests/report/catalogue.json's manifests). Paths of the checkout and of the output folder are
# replaced by placeholders first, so that two checkouts compare.
#
# Usage: tools/behaviour_hashes.sh OUT_DIR            print the hashes (OUT_DIR: scratch space)
#        tools/behaviour_hashes.sh OUT_DIR --check    compare with tools/behaviour_hashes.txt
# SEGUE=path/to/segue overrides the binary (default build/hosts/segue/segue of this checkout).
# Takes about 3 minutes on 2 idle cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(mkdir -p "$1" && cd "$1" && pwd)
check=0
[ "${2:-}" = --check ] && check=1
segue=${SEGUE:-$root/build/hosts/segue/segue}
segue=$(cd "$(dirname "$segue")" && pwd)/$(basename "$segue")
export SEGUE=$segue

# The samples (their own run.sh checks the regenerated demonstrations and refitted skills too).
bash "$root/samples/pick_and_place/run.sh" "$out/pick_and_place" > /dev/null
bash "$root/samples/pouring/run.sh" "$out/pouring" > /dev/null
bash "$root/samples/sweeping/run.sh" "$out/sweeping" > /dev/null 2>&1

# The catalogue: the line segue prints for every malformed input (--record's lines, with placeholders
# for the paths; the status lines are cut at 150 characters, so their text depends on the paths).
python3 "$root/tests/catalogue/run_catalogue.py" --segue "$segue" --source-dir "$root" \
  --work "$out/catalogue_work" --record | grep '^{' > "$out/catalogue.txt"

normalise() { sed -e "s#$root#<repo>#g" -e "s#$out#<out>#g" "$1"; }
{
  cd "$out"
  find pick_and_place pouring sweeping -type f \
    \( -name '*.model.json' -o -name metrics.json -o -name trajectory.csv -o -name 'demo_*.csv' \
       -o -name 'generated_demo.csv' -o -path '*/skills/*.json' -o -path 'sweeping/data/*' \) |
    LC_ALL=C sort | while read -r f; do
      printf '%s  %s\n' "$(normalise "$f" | sha256sum | cut -d' ' -f1)" "$f"
    done
  printf '%s  %s\n' "$(normalise catalogue.txt | sha256sum | cut -d' ' -f1)" catalogue.txt
} > "$out/hashes.txt"

if [ "$check" = 1 ]; then
  if diff -u "$root/tools/behaviour_hashes.txt" "$out/hashes.txt"; then
    echo "behaviour_hashes: all $(wc -l < "$out/hashes.txt") outputs identical"
  else
    echo "behaviour_hashes: outputs differ (above; the files are in $out)" >&2
    exit 1
  fi
else
  cat "$out/hashes.txt"
fi
