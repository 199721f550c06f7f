#!/bin/sh
# Second half of relocated_install.sh, run where the source and build trees are hidden.
# usage: from_prefix.sh WORK BUILD_DIR SOURCE_DIR
set -eu
work=$1
build_dir=$2
source_dir=$3
segue=$work/prefix/bin/segue
step() { printf '\n== %s\n' "$*"; }
unset SEGUE_PLUGIN_PATH SEGUE_CHECK_CHILD SEGUE_ALLOC_COUNTER SEGUE_SKILL_HOST

step "segue plugins from $work/prefix"
"$segue" plugins > "$work/plugins.txt" || { cat "$work/plugins.txt"; exit 1; }
cat "$work/plugins.txt"
for id in segue.ds_mlp segue.ds_linear segue.ds_lpv segue.vmp segue.dmp segue.gripper; do
   grep -q "$id" "$work/plugins.txt" || { echo "FAIL: $id not found"; exit 1; }
done
searched=$(grep '^Searched:' "$work/plugins.txt")
case "$searched" in
   *"$work/prefix/lib/segue/plugins"*) ;;
   *) echo "FAIL: the prefix's plugin folder is not searched: $searched"; exit 1 ;;
esac
case "$searched" in
   *"$build_dir"* | *"$source_dir"*) echo "FAIL: an installed segue searches a tree: $searched"; exit 1 ;;
esac

step "train and run a copy of the pick-and-place task"
cd "$work/task"
"$segue" train teacher_diagonal.json -o "$work/model.json" --quiet
status=0 # 1: a check of the sample failed (docs/results.md), not a failure of the install
"$segue" run teacher_diagonal.json --model "$work/model.json" -o "$work/run" --quiet || status=$?
[ "$status" -le 1 ] && test -f "$work/run/metrics.json" || { echo "FAIL: segue run: exit $status"; exit 1; }

step "the same run with the pick skill isolated (segue-skill-host from $work/prefix/libexec)"
python3 - "$work" << 'PYEOF'
import json, sys
work = sys.argv[1]
m = json.load(open(f"{work}/task/teacher_diagonal.json"))
m["skills"][0]["isolation"] = "process"
json.dump(m, open(f"{work}/task/teacher_isolated.json", "w"))
PYEOF
status=0
"$segue" run teacher_isolated.json --model "$work/model.json" -o "$work/run_isolated" --quiet || status=$?
[ "$status" -le 1 ] || { echo "FAIL: segue run with an isolated skill: exit $status"; exit 1; }
cmp "$work/run/trajectory.csv" "$work/run_isolated/trajectory.csv" ||
   { echo "FAIL: the isolated skill's run differs from the in-process one"; exit 1; }

step "segue check-plugin (children from $work/prefix/libexec)"
"$segue" check-plugin "$work/prefix/lib/segue/plugins/libsegue_gripper.so" --only-failed

step "an out-of-tree program built against $work/prefix"
cmake -S "$work/embed" -B "$work/embed-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
   -DCMAKE_BUILD_TYPE=Release > "$work/embed-configure.log" ||
   { cat "$work/embed-configure.log"; exit 1; }
cmake --build "$work/embed-build" -j2 > "$work/embed-build.log" ||
   { cat "$work/embed-build.log"; exit 1; }
"$work/embed-build/embed_run" teacher_diagonal.json "$work/model.json" > "$work/embed.txt"
cat "$work/embed.txt"
python3 - "$work/run/trajectory.csv" "$work/embed.txt" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
q_cli = [float(v) for k, v in rows[-1].items() if k.startswith("q_")]
lines = dict(line.split(" ", 1) for line in open(sys.argv[2]).read().splitlines())
q_embed = [float(v) for v in lines["q"].split()]
assert int(lines["steps"]) == len(rows), (lines["steps"], len(rows))
assert q_cli == q_embed, f"segue run ends at {q_cli}, the embedding program at {q_embed}"
print(f"the embedding program ends where segue run does ({len(rows)} steps, {len(q_cli)} joints)")
PY
step "samples/embedding (segue::Controller) built against $work/prefix"
cmake -S "$work/control_loop" -B "$work/control_loop-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
   -DCMAKE_BUILD_TYPE=Release > "$work/control_loop-configure.log" ||
   { cat "$work/control_loop-configure.log"; exit 1; }
cmake --build "$work/control_loop-build" -j2 > "$work/control_loop-build.log" ||
   { cat "$work/control_loop-build.log"; exit 1; }
loop=$work/control_loop-build/control_loop
"$loop" teacher_diagonal.json "$work/model.json" > "$work/loop.txt" ||
   { cat "$work/loop.txt"; echo "FAIL: control_loop at 1 kHz"; exit 1; }
cat "$work/loop.txt"
grep -q '^step() .*median .*p99 .*max' "$work/loop.txt" || { echo "FAIL: no step timing"; exit 1; }
# At the task's own rate and without sleeping it is `segue run` again: its final quantities (by
# name, at the last step's measured q) are trajectory.csv's second-to-last row.
"$loop" teacher_diagonal.json "$work/model.json" --rate 100 --no-sleep > "$work/loop100.txt"
python3 - "$work/run/trajectory.csv" "$work/loop100.txt" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
final = next(l for l in open(sys.argv[2]) if l.startswith("final:"))
parts = final[len("final:"):].split("=")
names = [parts[0].strip()] + [p.split()[-1] for p in parts[1:-1]]
values = [p.split()[:-1] for p in parts[1:-1]] + [parts[-1].split()]
for name, vals in zip(names, values):
    cli = [float(rows[-2][f"{name}[{i}]"]) for i in range(len(vals))]
    assert all(abs(float(v) - c) <= 1e-4 for v, c in zip(vals, cli)), (name, vals, cli)
print(f"control_loop at 100 Hz ends where segue run does ({', '.join(names)})")
PY

# The Python package (docs/python.md), when the build has it: importable from the prefix alone, it
# finds the prefix's plugins (not python3's prefix, not a tree) and writes the CLI's model file.
site=$(ls -d "$work"/prefix/lib/python3*/site-packages 2> /dev/null | head -n 1)
if [ -n "$site" ] && [ -d "$site/segue" ]; then
   step "the Python package from $site"
   "$segue" train teacher_diagonal.json -o "$work/model_seed5.json" --seed 5 --quiet
   PYTHONPATH=$site /usr/bin/python3 - "$work" "$build_dir" "$source_dir" <<'PY'
import os, sys
import segue
work, build_dir, source_dir = sys.argv[1:]
print("segue", segue.__version__, "from", os.path.dirname(segue.__file__))
found = segue.plugins()
searched = found["search_path"]
assert f"{work}/prefix/lib/segue/plugins" in searched, searched
assert not any(p.startswith(build_dir) or p.startswith(source_dir) for p in searched), searched
assert {"segue.ds_mlp", "segue.gripper"} <= {s["id"] for s in found["skills"]}, found
task = segue.Task.load("teacher_diagonal.json")
task.train(seed=5).save(f"{work}/model_python.json")
assert open(f"{work}/model_python.json", "rb").read() == open(f"{work}/model_seed5.json", "rb").read()
print("the installed package trains the CLI's model, byte for byte")
PY
fi

step "relocated install OK"
