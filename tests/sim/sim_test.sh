#!/usr/bin/env bash
# segue-sim through the real binary (docs/simulation.md): a one-seed pick-and-place run in MuJoCo,
# and bad input: an MJCF MuJoCo does not compile (exit 2, MuJoCo's text), overlapping bodies at the
# start, an object out of reach, a physics step that does not divide dt, an unknown key (exit 2, one
# line naming the file and JSON pointer, no output folder), a simulation that becomes unstable
# (exit 1 naming the step, the folder written whole, zero command), a push on an unknown body; a push on
# the wrist the blended skills recover from, and one on the box that tears it out of the grasp;
# frames rendered under xvfb-run (listed in metrics.json, a filmstrip in `segue report`) and, without a
# display, refused (asked for) or skipped with a warning (the default).
#
# usage: sim_test.sh SEGUE SEGUE_SIM SAMPLES_DIR WORK_DIR CASE
set -uo pipefail
segue=$1 sim=$2 samples=$3 work=$4/$5 case=$5
rm -rf "$work" && mkdir -p "$work"
pick=$samples/pick_and_place
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
py=/usr/bin/python3

# A variant of sim_generated.json: $1 = python statements on the manifest m, written to $work/m.json
# (with its paths made absolute).
variant() {
  "$py" - "$pick" "$work/m.json" "$1" <<'PY'
import json, os, sys
pick, out, code = sys.argv[1:]
m = json.load(open(os.path.join(pick, "sim_generated.json")))
m["robot"] = os.path.join(pick, m["robot"])
for d in m.get("training", {}).get("demonstrations", []):
    pass
m["training"]["demonstrations"] = [os.path.join(pick, d) if isinstance(d, str) else d
                                   for d in m["training"]["demonstrations"]]
exec(code)
json.dump(m, open(out, "w"), indent=1)
PY
}
# The same for the sweeping sample's sim_right_${2:-diagonal}.json.
sweep=$samples/sweeping
sweep_variant() {
  "$py" - "$sweep" "$work/m.json" "$1" "${2:-diagonal}" <<'PY'
import json, os, sys
here, out, code, weights = sys.argv[1:]
m = json.load(open(os.path.join(here, f"sim_right_{weights}.json")))
m["robot"] = os.path.join(here, m["robot"])
m["training"]["demonstrations"] = [os.path.join(here, d) for d in m["training"]["demonstrations"]]
for s in m["skills"]:
    s["config_file"] = os.path.join(here, s["config_file"])
exec(code)
json.dump(m, open(out, "w"), indent=1)
PY
}
# exit $1, one line on stderr naming $2, and no output folder.
expect_refused() {
  local expected=$1 name=$2 code=0
  shift 2
  "$@" > "$work/out.txt" 2> "$work/err.txt" || code=$?
  [ "$code" = "$expected" ] || fail "$case: exit $code, expected $expected ($(head -c 400 "$work/err.txt"))"
  [ "$(wc -l < "$work/err.txt")" = 1 ] || fail "$case: not one line: $(head -c 400 "$work/err.txt")"
  grep -qF -- "$name" "$work/err.txt" || fail "$case: the message does not name '$name': $(cat "$work/err.txt")"
  [ ! -e "$work/out" ] || fail "$case: an output folder was written"
  ls "$work" | grep -q 'tmp-' && fail "$case: a temporary was left"
}

case $case in
pick_and_place_one_seed)
  # The known-answer skills, trained with a short schedule (seed 0), run in MuJoCo: the box ends
  # within 2 cm of the place goal, off the tables in between, never dropped.
  (cd "$pick" && "$segue" train generated_diagonal.json -o "$work/model.json" --quiet) || fail "train"
  code=0
  (cd "$pick" && "$sim" sim_generated.json --model "$work/model.json" -o "$work/out" --quiet) || code=$?
  [ "$code" = 0 ] || fail "segue-sim exit $code: $(cat "$work/out/metrics.json" 2>/dev/null | head -c 3000)"
  for f in trajectory.csv metrics.json objects.csv model.xml; do
    [ -s "$work/out/$f" ] || fail "no $f"
  done
  # The same task and model run kinematically (q += dt·q̇), to compare with the measured joints.
  (cd "$pick" && "$segue" run sim_generated.json --model "$work/model.json" -o "$work/kinematic" --quiet) || true
  "$py" - "$work/out" "$work/kinematic" <<'PY' || fail "outputs"
import csv, json, sys
out, kinematic = sys.argv[1], sys.argv[2]
m = json.load(open(f"{out}/metrics.json"))
c = m["checks"]
assert c["box_at_place"]["pass"] and c["box_at_place"]["value"] <= 0.02, c["box_at_place"]
assert c["box_off_the_tables"]["pass"] and c["box_never_dropped"]["pass"], c
assert m["steps"] == m["planned_steps"] and m["status"]["ok"], m["status"]
assert m["simulation"]["objects"]["box"]["held_seconds"] > 0.5, m["simulation"]
rows = list(csv.DictReader(open(f"{out}/trajectory.csv")))
assert len(rows) == m["steps"]
# measured, not integrated: the joints differ from the kinematic run's (servo lag, gravity, the box
# blocking the fingers), but it is the same motion
kin = list(csv.DictReader(open(f"{kinematic}/trajectory.csv")))
assert len(kin) == len(rows)
joints = [k for k in rows[0] if k.startswith("q_")]
gap = max(abs(float(a[j]) - float(b[j])) for a, b in zip(rows, kin) for j in joints)
assert 1e-3 < gap < 0.6, gap
objs = list(csv.DictReader(open(f"{out}/objects.csv")))
assert len(objs) == m["steps"] + 1 and "box.x" in objs[0]
PY
  ;;
mjcf_does_not_compile)
  # A box of zero... a body whose name MuJoCo refuses twice (robot joint name reused by a body).
  variant 'm["simulation"]["bodies"][1]["name"] = "arm0"'
  expect_refused 2 "MuJoCo cannot compile the simulation model" "$sim" "$work/m.json" --manual -o "$work/out"
  grep -q "repeated name" "$work/err.txt" || fail "not MuJoCo's text: $(cat "$work/err.txt")"
  ;;
overlapping_bodies)
  variant 'm["variables"]["box_y"] = 0.11'
  expect_refused 2 "/simulation/bodies/0: 'box' and 'pick_rail_front' overlap" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
out_of_reach)
  variant 'm["variables"]["box_x"] = -1.6; m["variables"]["pick_rail_x"] = -1.6'
  expect_refused 2 "/simulation/bodies/0/position: 'box' is out of the robot's reach" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
timestep_not_divisor)
  variant 'm["simulation"]["timestep"] = 0.003'
  expect_refused 2 "m.json: /simulation/timestep: the physics step must divide" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
unknown_key)
  variant 'm["simulation"]["bodies"][0]["frction"] = 0.5'
  expect_refused 2 "/simulation/bodies/0" "$sim" "$work/m.json" --manual -o "$work/out"
  grep -q "friction" "$work/err.txt" || fail "no did-you-mean: $(cat "$work/err.txt")"
  # segue validate reads the section too
  expect_refused 2 "/simulation/bodies/0" "$segue" validate "$work/m.json"
  ;;
push_unknown_body)
  variant 'm["simulation"]["perturbations"] = [{"body": "elbow", "force": [0, -10, 0], "from": 1.0}]'
  expect_refused 2 "/simulation/perturbations/0/body: no body 'elbow' to push" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
pushed_wrist_recovers)
  # A 100 N push on the wrist link for 0.2 s during the transport: the box still ends at the goal.
  (cd "$pick" && "$segue" train generated_diagonal.json -o "$work/model.json" --quiet) || fail "train"
  variant 'm["simulation"]["perturbations"] = [{"body": "arm3", "force": [0, -100, 0], "from": 2.1, "duration": 0.2}]'
  code=0
  "$sim" "$work/m.json" --model "$work/model.json" -o "$work/out" --quiet || code=$?
  [ "$code" = 0 ] || fail "pushed: exit $code"
  # and a push that the blend cannot absorb is seen by the checks: 2 kN on the box pulls it out
  variant 'm["simulation"]["perturbations"] = [{"body": "box", "force": [0, -2000, 0], "from": 2.1, "duration": 0.2}]'
  code=0
  "$sim" "$work/m.json" --model "$work/model.json" -o "$work/out2" --quiet || code=$?
  [ "$code" = 1 ] || fail "torn out: exit $code"
  ;;
friction_above_one)
  variant 'm["simulation"]["bodies"][0]["friction"] = 1.5'
  expect_refused 2 "/simulation/bodies/0/friction: expected a friction coefficient in (0, 1]" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
unstable)
  # Servo gains far beyond what the physics step can integrate: MuJoCo's state blows up.
  variant 'm["simulation"]["robot"]["kp"] = 1e12; m["simulation"]["robot"]["finger_kp"] = 1e12'
  code=0
  "$sim" "$work/m.json" --manual -o "$work/out" --quiet 2> "$work/err.txt" || code=$?
  [ "$code" = 1 ] || fail "unstable: exit $code, expected 1 ($(cat "$work/err.txt"))"
  grep -q "step [0-9]*: the simulation became unstable" "$work/err.txt" || fail "unstable: $(cat "$work/err.txt")"
  "$py" - "$work/out" <<'PY' || fail "unstable: outputs"
import csv, json, sys
m = json.load(open(f"{sys.argv[1]}/metrics.json"))
assert not m["status"]["ok"] and m["status"]["fault"] == "non_finite_state", m["status"]
assert "became unstable" in m["status"]["message"] and m["simulation"]["unstable"]
assert m["steps"] < m["planned_steps"]
rows = list(csv.DictReader(open(f"{sys.argv[1]}/trajectory.csv")))
assert len(rows) == m["steps"]
for r in rows:
    for k, v in r.items():
        assert v not in ("nan", "-nan", "inf"), (k, v)
PY
  ;;
frames)
  # Frames at the phases /simulation/render asks for (under xvfb-run -a), listed in metrics.json in
  # step order, each a PNG of the asked size; `segue report` shows them as a filmstrip (inline) with
  # the simulation checks. The manual sequence: no training needed.
  variant 'm["simulation"]["render"] = {"phases": [0.5, 0.0, 1.0], "times": [1.25], "width": 160, "height": 120}'
  code=0
  xvfb-run -a "$sim" "$work/m.json" --manual -o "$work/out" --quiet 2> "$work/err.txt" || code=$?
  [ "$code" = 0 ] || [ "$code" = 1 ] || fail "segue-sim exit $code: $(cat "$work/err.txt")"
  [ ! -s "$work/err.txt" ] || fail "stderr: $(cat "$work/err.txt")"
  "$segue" report "$work/out" --quiet || fail "segue report"
  "$py" - "$work/out" <<'PY' || fail "frames"
import json, re, struct, sys
d = sys.argv[1]
m = json.load(open(f"{d}/metrics.json"))
frames = m["simulation"]["frames"]
assert [f["file"] for f in frames] == ["frame_phase_0.00.png", "frame_time_1.25s.png",
                                       "frame_phase_0.50.png", "frame_phase_1.00.png"], frames
assert [f["step"] for f in frames] == sorted(f["step"] for f in frames), frames
assert frames[0]["step"] == 0 and frames[1]["step"] == 125 and abs(frames[1]["time"] - 1.25) < 1e-9
assert abs(frames[2]["phase"] - 0.5) < 0.01 and frames[3]["phase"] == 1.0, frames
assert m["simulation"]["frames_skipped"] is None
sizes = set()
for f in frames:
    png = open(f"{d}/{f['file']}", "rb").read()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[12:16] == b"IHDR", f
    assert struct.unpack(">II", png[16:24]) == (160, 120), f
    sizes.add(png)
assert len(sizes) == len(frames), "two frames are the same picture"
html = open(f"{d}/report.html").read()
assert "<h2>Simulation checks</h2>" in html and "<h2>The run in pictures</h2>" in html
assert len(re.findall(r'<img alt="frame_[^"]*" src="data:image/png;base64,', html)) == 4
for c in ("box_at_place", "box_off_the_tables", "box_never_dropped"):
    assert f"<td>{c}</td><td>object_" in html, c
assert "phase 0.50 · t = 2.00 s · step 200" in html
PY
  # Run again into the same folder (its frames are ours to replace), then with --no-frames.
  xvfb-run -a "$sim" "$work/m.json" --manual -o "$work/out" --quiet --no-frames 2> "$work/err.txt"
  [ ! -s "$work/err.txt" ] || fail "stderr: $(cat "$work/err.txt")"
  ls "$work/out" | grep -q '^frame_' && fail "--no-frames: frames written"
  "$py" -c "import json,sys; s=json.load(open(sys.argv[1]))['simulation']; assert s['frames']==[] and s['frames_skipped']=='--no-frames', s" "$work/out/metrics.json" || fail "--no-frames metrics"
  ;;
frames_no_display)
  # No display: frames the manifest asks for are refused before the run (exit 2, one line naming
  # /simulation/render, no output); the default frames are skipped with a one-line warning.
  variant 'm["simulation"]["render"] = {"phases": [0.5]}'
  expect_refused 2 "/simulation/render" env -u DISPLAY -u WAYLAND_DISPLAY "$sim" "$work/m.json" --manual -o "$work/out"
  variant 'pass'
  code=0
  env -u DISPLAY -u WAYLAND_DISPLAY "$sim" "$work/m.json" --manual -o "$work/out" --quiet 2> "$work/err.txt" || code=$?
  [ "$code" = 0 ] || [ "$code" = 1 ] || fail "exit $code: $(cat "$work/err.txt")"
  [ "$(wc -l < "$work/err.txt")" = 1 ] && grep -q "warning: frames skipped" "$work/err.txt" || fail "no one-line warning: $(cat "$work/err.txt")"
  ls "$work/out" | grep -q '^frame_' && fail "frames written without a display"
  "$py" -c "import json,sys; s=json.load(open(sys.argv[1]))['simulation']; assert s['frames']==[] and 'no display' in s['frames_skipped'], s" "$work/out/metrics.json" || fail "metrics"
  "$segue" report "$work/out" --quiet || fail "segue report"
  grep -q "No frames were rendered (no display" "$work/out/report.html" || fail "the report does not say why there are no frames"
  ;;
sweeping_one_seed)
  # The sweeping sample's right arm (sim_right_full.json), full W trained with seed 0: the brush on
  # the hand sweeps at least 80 % of the 12 boxes from the table into the tray; the same run without
  # the brush (the hand's 2 cm sphere only) and the manual sequence move none into it.
  "$py" "$sweep/make_sim_manifests.py" --check || fail "the sweeping sim manifests are out of date"
  (cd "$sweep" && "$segue" train right_full.json -o "$work/model.json" --quiet) || fail "train"
  code=0
  (cd "$sweep" && "$sim" sim_right_full.json --model "$work/model.json" -o "$work/out" --quiet --no-frames) || code=$?
  [ "$code" = 0 ] || fail "segue-sim exit $code: $(head -c 2000 "$work/out/metrics.json" 2>/dev/null)"
  sweep_variant 'm["simulation"]["robot"]["tools"] = []' full
  code=0
  "$sim" "$work/m.json" --model "$work/model.json" -o "$work/no_brush" --quiet --no-frames || code=$?
  [ "$code" = 1 ] || fail "without the brush: exit $code, expected 1"
  "$py" - "$work/out" "$work/no_brush" "$sweep/sim_right_full.json" <<'PY' || fail "outputs"
import json, math, sys
m = json.load(open(f"{sys.argv[1]}/metrics.json"))
region = json.load(open(sys.argv[3]))["simulation"]["checks"][0]
c = m["checks"]["boxes_in_container"]
assert c["pass"] and c["value"] >= 0.8 and c["min"] == 0.8, c
assert m["steps"] == m["planned_steps"] and m["status"]["ok"], m["status"]
objects = m["simulation"]["objects"]
assert len(objects) == 12, objects.keys()
inside = sum(1 for o in objects.values()
             if all(region["lower"][i] <= o["final_position"][i] <= region["upper"][i] for i in range(3)))
assert abs(inside / 12 - c["value"]) < 1e-12, (inside, c)
n = json.load(open(f"{sys.argv[2]}/metrics.json"))
assert n["checks"]["boxes_in_container"]["value"] == 0.0, n["checks"]["boxes_in_container"]
PY
  ;;
tool_unknown_frame)
  sweep_variant 'm["simulation"]["robot"]["tools"][0]["frame"] = "palm"'
  expect_refused 2 "m.json: /simulation/robot/tools/0/frame: 'palm' is not a frame of the robot" "$sim" "$work/m.json" --manual -o "$work/out"
  sweep_variant 'm["simulation"]["robot"]["tools"][0]["size"] = [0.04, 0.06]'
  expect_refused 2 "m.json: /simulation/robot/tools/0/size: a box has 3 half sizes" "$sim" "$work/m.json" --manual -o "$work/out"
  sweep_variant 'm["simulation"]["robot"]["tools"][0]["colour"] = "red"'
  expect_refused 2 "m.json: /simulation/robot/tools/0" "$segue" validate "$work/m.json"
  ;;
region_bad_input)
  sweep_variant 'm["simulation"]["checks"][0]["bodies"][3] = "table"'
  expect_refused 2 "m.json: /simulation/checks/0/bodies/3: a fixed body does not move" "$sim" "$work/m.json" --manual -o "$work/out"
  sweep_variant 'm["simulation"]["checks"][0]["bodies"][3] = "box0"'
  expect_refused 2 "m.json: /simulation/checks/0/bodies/3: body listed twice" "$sim" "$work/m.json" --manual -o "$work/out"
  sweep_variant 'm["simulation"]["checks"][0]["upper"][2] = -0.3'
  expect_refused 2 "m.json: /simulation/checks/0/upper: expected each coordinate above" "$sim" "$work/m.json" --manual -o "$work/out"
  sweep_variant 'm["simulation"]["checks"][0]["min_fraction"] = 1.5'
  expect_refused 2 "m.json: /simulation/checks/0/min_fraction: expected a fraction in [0, 1]" "$segue" validate "$work/m.json"
  sweep_variant 'm["simulation"]["checks"][0]["body"] = "box0"'
  expect_refused 2 "m.json: /simulation/checks/0" "$sim" "$work/m.json" --manual -o "$work/out"
  ;;
*) fail "unknown case $case" ;;
esac
[ "$failures" = 0 ] && echo "sim: $case passed"
exit $((failures > 0))
