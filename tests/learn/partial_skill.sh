#!/usr/bin/env bash
# A skill that drives only part of its group's quantities must not capture the weight (issue: the
# paper's loss gives it weight 1 at every phase, pick and place then fail). The pick-and-place
# known-answer task (samples/pick_and_place/generated_diagonal.json) with a third wrist skill,
# org.segue.test.orbit, on the position only: trained with the default loss, the orbit's weight
# stays ≤ 0.05 and every check of the sample passes. The paper loss's weight on it is printed for
# the record: this orbit does not trigger that loss's degeneracy on this exactly reproducible
# demonstration (tests/learn/test_train.cpp has the case that does).
# Usage: partial_skill.sh SEGUE SAMPLE_DIR ORBIT_PLUGIN_DIR
set -euo pipefail
segue=$1 sample=$2 plugins=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export SEGUE_PLUGIN_PATH=$plugins

python3 - "$sample" "$work" <<'PY'
import json, os, sys
sample, work = sys.argv[1:]
m = json.load(open(os.path.join(sample, "generated_diagonal.json")))
m["robot"] = os.path.join(sample, m["robot"])
m["training"]["demonstrations"] = [os.path.join(sample, d) for d in m["training"]["demonstrations"]]
m["skills"].insert(2, {"name": "orbit", "plugin": "org.segue.test.orbit", "config": {},
                       "bind": {"position": "wrist.position"}})
m["checks"] = [c for c in m["checks"] if c["type"] != "weight_rmse"]
m["training"].pop("loss", None)
json.dump(m, open(os.path.join(work, "default.json"), "w"), indent=1)
m["training"]["loss"] = "paper"
json.dump(m, open(os.path.join(work, "paper.json"), "w"), indent=1)
PY

for variant in default paper; do
  "$segue" train "$work/$variant.json" -o "$work/$variant.model.json" --quiet
  status=0
  "$segue" run "$work/$variant.json" --model "$work/$variant.model.json" -o "$work/$variant" --quiet || status=$?
  [ "$status" -le 1 ] || { echo "segue run $variant: exit $status" >&2; exit 1; }
done

python3 - "$work" <<'PY'
import csv, json, os, sys
work = sys.argv[1]
def outcome(variant):
    rows = list(csv.DictReader(open(os.path.join(work, variant, "trajectory.csv"))))
    orbit = max(float(r["w_orbit"]) for r in rows)
    checks = json.load(open(os.path.join(work, variant, "metrics.json")))["checks"]
    return orbit, checks
orbit, checks = outcome("default")
failed = [name for name, c in checks.items() if not c["pass"]]
print(f"default loss: orbit weight ≤ {orbit:.4f}; checks failed: {failed or 'none'}")
paper_orbit, _ = outcome("paper")
print(f"paper loss: orbit weight up to {paper_orbit:.4f}")
ok = orbit <= 0.05 and not failed
sys.exit(0 if ok else 1)
PY
