"""The host against rogue plugins, through the real segue binary (docs/robustness.md).

usage: test_rogue.py SEGUE ROGUE_PLUGIN_DIR PICK_AND_PLACE_DIR WORK_DIR

Loading rogues (static constructors that throw, abort, print or hang) sit on SEGUE_PLUGIN_PATH:
commands that do not use them must work, and `plugins --json` must stay JSON. The run-time rogue
(exit(0), a 2 s sleep, printing in evaluate) must not make `run`/`train` look successful.
"""
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

segue, rogues, sample, work = map(os.path.abspath, sys.argv[1:5])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
cache_home = os.path.join(work, "cache")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def lib(kind):
    return os.path.join(rogues, f"libsegue_rogue_{kind}.so")


loading = ["ctor_throw", "ctor_abort", "ctor_print", "ctor_hang", "ctor_grow"]
loading_dir = os.path.join(work, "loading")
os.makedirs(loading_dir)
for kind in loading:
    shutil.copy(lib(kind), loading_dir)
runtime_dir = os.path.join(work, "runtime")
os.makedirs(runtime_dir)
shutil.copy(lib("runtime"), runtime_dir)


def run(*args, path=loading_dir, timeout=120, env_extra=None):
    env = dict(os.environ, SEGUE_PLUGIN_PATH=path, XDG_CACHE_HOME=cache_home, SEGUE_SCAN_TIMEOUT="2")
    env.update(env_extra or {})
    try:
        p = subprocess.run([segue, *args], capture_output=True, text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "", f"timed out after {timeout} s"
    return p.returncode, p.stdout, p.stderr


def manifest(rogue=None, training=True):
    m = json.load(open(os.path.join(sample, "generated_diagonal.json")))
    m["robot"] = os.path.join(sample, m["robot"])
    m.pop("training")
    m["checks"] = []
    m["weights"] = {"type": "baseline"}
    if rogue is not None:
        m["skills"].append({"name": "rogue", "plugin": "org.segue.rogue.runtime",
                            "config": {"attractor": [-4.0, 0.0], "fault": rogue, "after": 5},
                            "bind": {"position": "wrist.position"}})
    if not training:
        return m
    m["training"] = {"demonstrations": [os.path.join(work, "demo.csv")],
                     "columns": {"phase": "s", "wrist.position": ["x", "y"],
                                 "wrist.orientation": ["ori_x", "ori_y"],
                                 "gripper.joints": ["q_lf0", "q_lf1", "q_lf2", "q_rf0", "q_rf1", "q_rf2"]}}
    return m


def write(name, m):
    path = os.path.join(work, name)
    json.dump(m, open(path, "w"), indent=1)
    return path


# ---- Loading rogues: scanned out of process, rejected with the reason, the host goes on ----
clean = write("clean.json", manifest())
code, out, err = run("validate", write("no_training.json", manifest(training=False)))
check(code == 0, f"validate of a task that uses no rogue: exit {code}: {err}")
check("rogue: printed" not in out, f"a constructor's output is not on stdout: {out!r}")
code, out, err = run("plugins", "--json")
check(code == 0, f"plugins --json: exit {code}: {err}")
try:
    listing = json.loads(out)
except ValueError:
    listing = None
    check(False, f"plugins --json is JSON: {out!r}")
if listing is not None:
    reasons = {os.path.basename(r["library"]): r["reason"] for r in listing["rejected"]}
    check("aborted while loading: SIGABRT" in reasons.get("libsegue_rogue_ctor_throw.so", ""),
          f"a throwing constructor is rejected as aborted: {reasons}")
    check("aborted while loading: SIGABRT" in reasons.get("libsegue_rogue_ctor_abort.so", ""),
          f"an aborting constructor is rejected as aborted: {reasons}")
    check("hung while loading" in reasons.get("libsegue_rogue_ctor_hang.so", ""),
          f"a hanging constructor is rejected as hung: {reasons}")
    check("endless" not in reasons.get("libsegue_rogue_ctor_hang.so", "x") and
          "memory grew" not in reasons.get("libsegue_rogue_ctor_hang.so", "x"),
          f"a hanging constructor's memory did not grow: {reasons}")
    check("hung while loading" in reasons.get("libsegue_rogue_ctor_grow.so", "") and
          "memory grew" in reasons.get("libsegue_rogue_ctor_grow.so", ""),
          f"a constructor that allocates without end is rejected, its memory named: {reasons}")
    ids = [s["id"] for s in listing["skills"]]
    check("org.segue.rogue.ctor_print" in ids, f"a printing constructor's skill is listed: {ids}")
    check(all(r["library"].startswith("/") for r in listing["rejected"]), "rejected paths are absolute")

# The cache: a second listing reads it; a corrupt cache is ignored and rewritten.
cache_file = os.path.join(cache_home, "segue", "plugin-scan.json")
check(os.path.isfile(cache_file), f"the scan cache is written to {cache_file}")
os.makedirs(os.path.dirname(cache_file), exist_ok=True)
with open(cache_file, "w") as f:
    f.write("{ not json")
code, out, err = run("plugins", "--json")
check(code == 0 and out.startswith("{"), f"a corrupt cache is ignored: exit {code}: {err}")
try:
    check("entries" in json.load(open(cache_file)), "a corrupt cache is rewritten")
except ValueError:
    check(False, "a corrupt cache is rewritten as JSON")

# A task that uses a skill of a rejected library: the message names the library and its reason.
uses_abort = manifest(training=False)
uses_abort["skills"].append({"name": "bad", "plugin": "org.segue.rogue.ctor_abort",
                             "config": {"attractor": [0.0, 0.0]}, "bind": {"position": "wrist.position"}})
code, out, err = run("validate", write("uses_abort.json", uses_abort))
check(code != 0 and "libsegue_rogue_ctor_abort.so" in err and "SIGABRT" in err,
      f"a missing skill names the rejected library and its reason: exit {code}: {err}")


# ---- `segue plugins` time, cold and warm cache (median of 5; the hang rogue is left out) ----
def median_seconds(cold):
    times = []
    for _ in range(5):
        if cold and os.path.exists(cache_file):
            os.remove(cache_file)
        t0 = time.perf_counter()
        run("plugins", "--json", path=timing_dir)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


timing_dir = os.path.join(work, "timing")
os.makedirs(timing_dir)
for kind in ("ctor_throw", "ctor_abort", "ctor_print", "runtime"):
    shutil.copy(lib(kind), timing_dir)
print(f"segue plugins (4 rogue libraries + the bundled ones): cold cache {median_seconds(True) * 1e3:.0f} ms, "
      f"warm cache {median_seconds(False) * 1e3:.0f} ms (median of 5)")

# ---- Run-time rogues ----
path_both = runtime_dir
demo_profile = os.path.join(work, "profile.csv")
with open(demo_profile, "w") as f:
    f.write("s,w_pick,w_place,w_close,w_open\n0,0.5,0.25,0.5,0.5\n1,0.25,0.5,0.5,0.5\n")
code, out, err = run("generate", clean, "--profile", demo_profile, "-o", os.path.join(work, "demo.csv"),
                     "--quiet", path=path_both)
check(code == 0, f"generate: exit {code}: {err}")
# A model for the tasks with the rogue (the fingerprint ignores configs: one model for all faults).
code, out, err = run("train", write("none.json", manifest("none")), "-o", os.path.join(work, "model.json"),
                     "--quiet", path=path_both)
check(code == 0, f"train (no fault): exit {code}: {err}")
model = os.path.join(work, "model.json")

for fault in ("exit", "sleep"):
    out_dir = os.path.join(work, f"run_{fault}")
    t0 = time.perf_counter()
    code, out, err = run("run", write(f"{fault}.json", manifest(fault)), "--model", model, "-o", out_dir,
                         "--quiet", path=path_both, timeout=60)
    seconds = time.perf_counter() - t0
    check(code == 3, f"run with a skill that calls {fault}: exit 3 expected, got {code}: {err}")
    check("'rogue'" in err or "org.segue.rogue.runtime" in err, f"{fault}: the message names the skill: {err!r}")
    if fault == "sleep":
        check(seconds < 20, f"sleep: the watchdog stops the run in time ({seconds:.1f} s)")

code, out, err = run("train", write("train_exit.json", manifest("exit")), "-o",
                     os.path.join(work, "model_exit.json"), "--quiet", path=path_both, timeout=60)
check(code == 3, f"train with a skill that calls exit: exit 3 expected, got {code}: {err}")
check("'rogue'" in err or "org.segue.rogue.runtime" in err, f"train exit: the message names the skill: {err!r}")
check(not os.path.exists(os.path.join(work, "model_exit.json")), "train exit: no model written")

# A skill that prints in evaluate does not corrupt a command's stdout (`bench --json`).
code, out, err = run("bench", write("print.json", manifest("print")), "--model", model, "--steps", "20",
                     "--json", path=path_both)
check(code == 0, f"bench with a printing skill: exit {code}: {err}")
try:
    json.loads(out)
except ValueError:
    check(False, f"bench --json stays JSON with a printing skill: {out!r}")

# ---- Isolated skills ("isolation": "process"): a crash, a hang or an exit costs that skill only ----
def isolated(fault):
    m = manifest(fault)
    m["skills"][-1]["isolation"] = "process"
    return m


def trajectory(out_dir):
    path = os.path.join(out_dir, "trajectory.csv")
    return open(path).read() if os.path.isfile(path) else None


# No fault: the same run as in the host's process, byte for byte.
runs = {}
for name, m in (("inprocess_none", manifest("none")), ("isolated_none", isolated("none"))):
    runs[name] = os.path.join(work, f"run_{name}")
    code, out, err = run("run", write(f"{name}.json", m), "--model", model, "-o", runs[name], "--quiet",
                         path=path_both, timeout=60)
    check(code in (0, 1), f"{name}: the run completes: exit {code}: {err}")
check(trajectory(runs["isolated_none"]) is not None and
      trajectory(runs["isolated_none"]) == trajectory(runs["inprocess_none"]),
      "an isolated skill runs exactly as in the host's process (trajectory.csv identical)")

planned = len((trajectory(runs["inprocess_none"]) or "").splitlines())
for fault in ("abort", "segv", "double_free", "exit", "sleep"):
    out_dir = os.path.join(work, f"run_isolated_{fault}")
    t0 = time.perf_counter()
    code, out, err = run("run", write(f"isolated_{fault}.json", isolated(fault)), "--model", model, "-o",
                         out_dir, "--quiet", path=path_both, timeout=60)
    seconds = time.perf_counter() - t0
    check(code == 3, f"isolated {fault}: exit 3 expected (the host survives), got {code}: {err}")
    check("skill 'rogue' excluded" in err, f"isolated {fault}: the skill is excluded, named: {err!r}")
    check(os.path.isfile(os.path.join(out_dir, "metrics.json")) and trajectory(out_dir) is not None,
          f"isolated {fault}: the run's outputs are written")
    if os.path.isfile(os.path.join(out_dir, "metrics.json")):
        completed = len(trajectory(out_dir).splitlines())
        check(completed == planned, f"isolated {fault}: the others finish the run ({completed}/{planned} rows)")
    expected = {"abort": "SIGABRT (Aborted)", "segv": "SIGSEGV (Segmentation fault)", "double_free": "SIGABRT (Aborted)",
                "exit": "ended with status 0", "sleep": "did not return from evaluate"}[fault]
    check(expected in err, f"isolated {fault}: the message says how its process ended ({expected!r}): {err!r}")
    if fault == "sleep":
        check(seconds < 20, f"isolated sleep: the hung skill is stopped in time ({seconds:.1f} s)")

# The same crash in the host's own process ends the host: what isolation is for.
code, out, err = run("run", write("inprocess_abort.json", manifest("abort")), "--model", model, "-o",
                     os.path.join(work, "run_inprocess_abort"), "--quiet", path=path_both, timeout=60)
check(code not in (0, 1, 2, 3), f"abort in the host's process ends the host (exit {code})")
check(not os.path.exists(os.path.join(work, "run_inprocess_abort")), "and leaves no output folder")

# A skill that cannot be created in its process: the reason, exit 2 for a bad config.
bad = isolated("none")
bad["skills"][-1]["config"]["attractor"] = "not a list"
code, out, err = run("validate", write("isolated_bad_config.json", bad), path=path_both)
check(code == 2 and "/skills/4/config" in err, f"isolated bad config: exit 2 naming the config: exit {code}: {err}")
bad = isolated("none")
bad["skills"][-1]["isolation"] = "thread"
code, out, err = run("validate", write("isolated_bad_mode.json", bad), path=path_both)
check(code == 2 and "/skills/4/isolation" in err, f"isolation 'thread': exit 2 naming the field: exit {code}: {err}")

# Faults outside evaluate: in the skill's constructor (creation), reset() (the run's start) and the
# destructor (after the run). Creation: exit 3 naming the skill and how its process ended, no
# output folder (no run). Reset: a run-time fault at step 0 (the skill excluded, the others run,
# exit 3, outputs written). The destructor: the run is done, its outputs are kept, the exit code
# is the run's own.
for fault, where in (("abort", "create"), ("segv", "reset"), ("exit", "reset"), ("abort", "destroy"),
                     ("double_free", "destroy")):
    m = isolated(fault)
    m["skills"][-1]["config"]["in"] = where
    out_dir = os.path.join(work, f"run_isolated_{fault}_in_{where}")
    code, out, err = run("run", write(f"isolated_{fault}_in_{where}.json", m), "--model", model, "-o",
                         out_dir, "--quiet", path=path_both, timeout=60)
    what = f"isolated {fault} in {where}"
    if where == "destroy":
        check(code == 0 or code == 1, f"{what}: the run's own exit code (0 or 1), got {code}: {err}")
        check(trajectory(out_dir) is not None and
              trajectory(out_dir) == trajectory(runs["isolated_none"]),
              f"{what}: the run's outputs are written, as without the fault")
        continue
    check(code == 3, f"{what}: exit 3 expected, got {code}: {err}")
    check("rogue" in err, f"{what}: the message names the skill: {err!r}")
    ended = {"abort": "SIGABRT", "segv": "SIGSEGV", "exit": "status 0"}[fault]
    check(ended in err, f"{what}: the message says how its process ended ({ended!r}): {err!r}")
    if where == "create":
        check(not os.path.exists(out_dir), f"{what}: no output folder")
        continue
    check("skill 'rogue' excluded" in err, f"{what}: the skill is excluded, named: {err!r}")
    rows = len((trajectory(out_dir) or "").splitlines())
    check(rows == planned, f"{what}: the others finish the run ({rows}/{planned} rows)")

print(f"{len(failures)} failed" if failures else "all rogue checks passed")
sys.exit(1 if failures else 0)
