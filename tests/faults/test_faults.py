"""Run-time faults through the real segue binary and a fault-injecting plugin.

usage: test_faults.py SEGUE FAULTY_PLUGIN PICK_AND_PLACE_DIR WORK_DIR
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

segue, plugin, sample, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def manifest(fault, after=50, budget_us=0, only_faulty_on_fingers=False):
    m = json.load(open(os.path.join(sample, "generated_diagonal.json")))
    m["robot"] = os.path.join(sample, m["robot"])
    m.pop("training")
    m["checks"] = [c for c in m["checks"] if c["type"] not in ("weight_rmse", "path_rmse")]
    m["weights"] = {"type": "baseline"}
    faulty = {"name": "faulty", "plugin": "org.segue.test.faulty",
              "config": {"attractor": [-4.0, 0.0], "gain": 1.0, "fault": fault, "after": after,
                         "busy_us": 150000},
              "bind": {"position": "wrist.position"}}
    if only_faulty_on_fingers:
        m["skills"] = [s for s in m["skills"] if s["name"] not in ("open", "close")]
        faulty["config"]["attractor"] = [1.0] * 6
        faulty["bind"] = {"position": "gripper.joints"}
        m["checks"] = []
    m["skills"].append(faulty)
    m["training"] = {"demonstrations": [os.path.join(work, "demo.csv")],
                     "columns": {"phase": "s", "wrist.position": ["x", "y"],
                                 "wrist.orientation": ["ori_x", "ori_y"],
                                 "gripper.joints": ["q_lf0", "q_lf1", "q_lf2", "q_rf0", "q_rf1", "q_rf2"]}}
    m["execution"]["skill_time_budget_us"] = budget_us
    return m


def write(name, m):
    path = os.path.join(work, name)
    json.dump(m, open(path, "w"), indent=1)
    return path


def run(*args):
    p = subprocess.run([segue, *args, "--plugin-path", plugin], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


# A demonstration without faults, and a baseline model of it (the fit is instant).
with open(os.path.join(work, "profile.csv"), "w") as f:
    f.write("s,w_pick,w_place,w_close,w_open,w_faulty\n0,0.5,0.25,0.5,0.5,0.25\n1,0.25,0.5,0.5,0.5,0.25\n")
clean = write("clean.json", manifest("none"))
code, out, err = run("generate", clean, "--profile", os.path.join(work, "profile.csv"),
                     "-o", os.path.join(work, "demo.csv"), "--quiet")
check(code == 0, f"generate exit {code}: {err}")
code, out, err = run("train", clean, "-o", os.path.join(work, "model.json"), "--quiet")
check(code == 0, f"train exit {code}: {err}")
code, out, err = run("run", clean, "--model", os.path.join(work, "model.json"), "-o",
                     os.path.join(work, "clean"), "--quiet")
check(code in (0, 1), f"a clean run exits 0 or 1, got {code}: {err}")
check(json.load(open(os.path.join(work, "clean", "metrics.json")))["excluded"] == [],
      "a clean run excludes nothing")

# The host turns a non-finite output into an error before the executor sees it (SkillInstance checks
# every output), so a NaN arrives as skill_error with the reason in the message.
for fault, budget, expected in (("error", 0, "skill_error"), ("nan", 0, "skill_error"),
                                ("slow", 100000, "skill_overrun")):
    # busy 150 ms against a 100 ms budget: a well-behaved call preempted on a loaded machine (a few
    # time slices, milliseconds) stays far inside the budget; it was 2 ms, which preemption crossed.
    path = write(f"{fault}.json", manifest(fault, budget_us=budget))
    out_dir = os.path.join(work, fault)
    code, out, err = run("run", path, "--model", os.path.join(work, "model.json"), "-o", out_dir,
                         "--quiet")
    check(code == 3, f"{fault}: exit code 3 expected, got {code}")
    check("skill 'faulty' excluded at step 50" in err, f"{fault}: stderr names the skill and step: {err!r}")
    check(fault != "nan" or "not finite" in err, f"nan: the reason says the output was not finite: {err!r}")
    metrics = json.load(open(os.path.join(out_dir, "metrics.json")))
    excluded = metrics["excluded"]
    check(len(excluded) == 1 and excluded[0]["skill"] == "faulty" and excluded[0]["step"] == 50
          and excluded[0]["fault"] == expected, f"{fault}: metrics.json excluded = {excluded}")
    check(metrics["status"]["ok"] and metrics["steps"] == 400, f"{fault}: the run goes on to the end")
    rows = list(csv.DictReader(open(os.path.join(out_dir, "trajectory.csv"))))
    check(all(math.isfinite(float(v)) for r in rows for v in r.values()), f"{fault}: all values finite")
    # From the exclusion on, the faulty skill weighs nothing and pick + place share its group's weight.
    after = rows[60]
    check(float(after["w_faulty"]) == 0.0, f"{fault}: excluded weight is 0, got {after['w_faulty']}")
    check(abs(float(after["w_pick"]) + float(after["w_place"]) - 1.0) < 1e-12,
          f"{fault}: pick and place take over the group (sum {float(after['w_pick']) + float(after['w_place'])})")
    before = rows[10]
    check(float(before["w_faulty"]) > 0.05, f"{fault}: before the fault it has a weight of its own")
    # The remaining skills still reach the place goal (the faulty attractor no longer pulls).
    place = json.load(open(os.path.join(out_dir, "metrics.json")))["checks"]["place_distance"]["value"]
    clean_place = json.load(open(os.path.join(work, "clean", "metrics.json")))["checks"]["place_distance"]["value"]
    check(place < clean_place, f"{fault}: without the faulty attractor the wrist ends nearer the place goal "
                               f"({place} vs {clean_place})")

# `segue bench` counts heap allocations in the control step, the plugins' included (it re-executes
# itself with the allocation counter shim preloaded): none for the clean task, about one per step
# once the faulty skill allocates in every evaluate() (after 50 of each replay's 400 steps).
def bench_allocations(path):
    code, out, err = run("bench", path, "--model", os.path.join(work, "model.json"), "--steps", "800",
                         "--json")
    check(code == 0, f"bench {path}: exit {code}: {err}")
    return json.loads(out)["allocations_per_step"] if code == 0 else None


check(bench_allocations(clean) == 0, "bench: the clean task's control step allocates nothing")
allocating = bench_allocations(write("allocate.json", manifest("allocate")))
if os.environ.get("SEGUE_SANITIZE") == "1":  # no counter under ASan: bench counts nothing
    check(allocating == 0, f"bench under ASan counts nothing, got {allocating}")
else:
    check(allocating is not None and 0.8 <= allocating <= 1.0,
          f"bench: an allocating skill is counted, about 7/8 allocation per step, got {allocating}")

# No skill left for a quantity: zero command from then on, no jump, exit 3.
lonely = manifest("nan", after=30, only_faulty_on_fingers=True)
lonely["training"]["demonstrations"] = [os.path.join(work, "demo_lonely.csv")]
path = write("lonely.json", lonely)
lonely_clean = write("lonely_clean.json", dict(lonely, skills=[
    dict(s, config=dict(s["config"], fault="none")) if s["name"] == "faulty" else s for s in lonely["skills"]]))
code, out, err = run("generate", lonely_clean, "--profile", os.path.join(work, "profile.csv"), "-o",
                     os.path.join(work, "demo_lonely.csv"), "--quiet")
check(code == 0, f"generate (lonely) exit {code}: {err}")
# Trained on the clean variant: the fingerprint ignores configs, so the model fits the faulty one too.
code, out, err = run("train", lonely_clean, "-o", os.path.join(work, "lonely.model.json"), "--quiet")
check(code == 0, f"train (lonely) exit {code}: {err}")
code, out, err = run("run", path, "--model", os.path.join(work, "lonely.model.json"), "-o",
                     os.path.join(work, "lonely"), "--quiet")
check(code == 3, f"no skill left: exit 3 expected, got {code}")
metrics = json.load(open(os.path.join(work, "lonely", "metrics.json")))
check(metrics["status"]["fault"] == "no_skill_left" and metrics["status"]["step"] == 30,
      f"no skill left: status {metrics['status']}")
check("gripper.joints" in metrics["status"]["message"], "the message names the quantity")
rows = list(csv.DictReader(open(os.path.join(work, "lonely", "trajectory.csv"))))
check(len(rows) == 30 and all(math.isfinite(float(v)) for r in rows for v in r.values()),
      f"the trajectory stops at the fault with finite values ({len(rows)} rows)")

print(f"{len(failures)} failed" if failures else "all fault checks passed")
sys.exit(1 if failures else 0)
