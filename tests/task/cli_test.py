#!/usr/bin/env python3
"""CLI tests of `segue train|run|bench|validate|generate`, one case per ctest test.

usage: cli_test.py --segue BIN --samples DIR --rogues DIR --work DIR CASE

Every case works on copies of the pick-and-place sample's manifests in a fresh folder under --work
(relative paths rewritten to absolute, then one thing mutated), runs the real binary, and checks the
exit code, stderr and the files written. Exit 0 pass, 1 fail (with the reason on stderr).
"""
import argparse
import copy
import filecmp
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import cli_case  # noqa: E402
from cli_case import Failure, expect, expect_bad_input, expect_code  # noqa: E402

ARGS = None
WORK = None


def segue(*argv, env=None):
    return cli_case.run(ARGS.segue, argv, env)


# ---- manifests -----------------------------------------------------------------------------------

def absolute(path, base):
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(base, path))


def absolutize_files(config, base):
    """The plugin-config convention: string values of keys ending in _file are paths."""
    if isinstance(config, dict):
        for key, value in config.items():
            if isinstance(value, str) and key.endswith("_file") and len(key) > 5:
                config[key] = absolute(value, base)
            else:
                absolutize_files(value, base)
    elif isinstance(config, list):
        for value in config:
            absolutize_files(value, base)


def sample(name):
    """A sample manifest with every relative path made absolute, so that a copy works anywhere."""
    with open(os.path.join(ARGS.samples, name + ".json")) as f:
        m = json.load(f)
    base = ARGS.samples
    if isinstance(m["robot"], str):
        m["robot"] = absolute(m["robot"], base)
    for skill in m["skills"]:
        absolutize_files(skill.get("config", {}), base)
        if "config_file" in skill:
            skill["config_file"] = absolute(skill["config_file"], base)
    for i, demo in enumerate(m.get("training", {}).get("demonstrations", [])):
        if isinstance(demo, str):
            m["training"]["demonstrations"][i] = absolute(demo, base)
        else:
            demo["file"] = absolute(demo["file"], base)
    return m


def write_json(name, value):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        json.dump(value, f, indent=2)
    return path


def quick(m, epochs=200):
    m = copy.deepcopy(m)
    m["training"]["epochs"] = epochs
    m["training"]["full_epochs"] = epochs
    return m


def fresh_dir(name):
    path = os.path.join(WORK, name)
    os.makedirs(path)
    return path


def read_csv_lines(path):
    with open(path) as f:
        return f.read().splitlines()


def write_demo(name, lines):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def demo_lines():
    return read_csv_lines(os.path.join(ARGS.samples, "data", "demo_single.csv"))


def set_field(line, index, value):
    fields = line.split(",")
    fields[index] = value
    return ",".join(fields)


_model_cache = {}


def teacher_model(epochs=200, seed=None):
    """A quickly trained teacher_diagonal model file."""
    key = (epochs, seed)
    if key not in _model_cache:
        manifest = write_json(f"teacher_{epochs}.json", quick(sample("teacher_diagonal"), epochs))
        model = os.path.join(WORK, f"teacher_{epochs}_{seed}.model.json")
        extra = [] if seed is None else ["--seed", seed]
        expect_code(segue("train", manifest, "-o", model, "--quiet", *extra), 0)
        _model_cache[key] = model
    return _model_cache[key]


# Each manifest error is tried through `train` (-o a file in an empty folder), `run` (-o a folder that
# does not exist yet) and `validate`: each must refuse with exit 2 and write nothing.
def expect_manifest_refused(manifest, *needles, commands=("train", "run", "validate")):
    out = fresh_dir("out")
    if "train" in commands:
        expect_bad_input(segue("train", manifest, "-o", os.path.join(out, "model.json")), *needles, out_dir=out)
    if "run" in commands:
        expect_bad_input(segue("run", manifest, "--model", teacher_model(), "-o", os.path.join(out, "run")),
                         *needles, out_dir=out)
    if "validate" in commands:
        expect_bad_input(segue("validate", manifest), *needles)
    shutil.rmtree(out)


# A demonstration is needed whole by training; `run` reads it only for its checks (values, columns).
TRAINING = ("train", "validate")


def demo_variant(lines, name="demo.csv"):
    demo = write_demo(name, lines)
    m = quick(sample("teacher_diagonal"))
    m["training"]["demonstrations"] = [demo]
    return write_json("manifest.json", m), demo


# ---- cases: bad demonstrations -------------------------------------------------------------------

def case_demo_missing_column():
    lines = demo_lines()
    iy = lines[0].split(",").index("y")
    manifest, demo = demo_variant([",".join(f for i, f in enumerate(l.split(",")) if i != iy) for l in lines])
    expect_manifest_refused(manifest, demo, "column 'y'")


def case_demo_nan():
    lines = demo_lines()
    iy = lines[0].split(",").index("y")
    lines[10] = set_field(lines[10], iy, "nan")  # file line 11
    manifest, demo = demo_variant(lines)
    expect_manifest_refused(manifest, demo, "line 11", "column 'y'")


def case_demo_too_few_rows():
    manifest, demo = demo_variant(demo_lines()[:3])  # header + 2 rows
    expect_manifest_refused(manifest, demo, "2 data rows", "at least 3", commands=TRAINING)
    # 3 rows are enough
    manifest, _ = demo_variant(demo_lines()[:4], "demo3.csv")
    expect_code(segue("validate", manifest), 0)


def case_demo_non_monotonic_phase():
    lines = demo_lines()
    i_s = lines[0].split(",").index("s")
    lines[20] = set_field(lines[20], i_s, lines[18].split(",")[i_s])  # file line 21 goes back in phase
    manifest, demo = demo_variant(lines)
    expect_manifest_refused(manifest, demo, "line 21", "column 's'", commands=TRAINING)


def case_demo_line_numbers_after_blank_line():
    """[bug] A blank line before the bad row: the error must still name the file's own line number."""
    lines = demo_lines()
    i_s = lines[0].split(",").index("s")
    lines.insert(5, "")                      # a blank line 6
    lines[21] = set_field(lines[21], i_s, "0")  # file line 22: the phase drops to 0
    manifest, demo = demo_variant(lines)
    expect_manifest_refused(manifest, demo, "line 22", "column 's'", commands=TRAINING)


# ---- cases: model files from another task --------------------------------------------------------

def case_model_other_weight_type():
    full = write_json("full.json", quick(sample("teacher_full"), 20))
    model = os.path.join(WORK, "full.model.json")
    expect_code(segue("train", full, "-o", model, "--quiet"), 0)
    diagonal = write_json("diagonal.json", quick(sample("teacher_diagonal")))
    out = fresh_dir("out")
    expect_bad_input(segue("run", diagonal, "--model", model, "-o", os.path.join(out, "run")),
                     model, "made for another task", "/fingerprint/weights", out_dir=out)
    expect_bad_input(segue("bench", diagonal, "--model", model, "--steps", 10), model, "/fingerprint/weights")


def case_model_other_weight_type_names_the_type():
    """[bug] A full model given to a diagonal task: the error must name the weight type."""
    full = write_json("full.json", quick(sample("teacher_full"), 20))
    model = os.path.join(WORK, "full.model.json")
    expect_code(segue("train", full, "-o", model, "--quiet"), 0)
    diagonal = write_json("diagonal.json", quick(sample("teacher_diagonal")))
    out = fresh_dir("out")
    expect_bad_input(segue("run", diagonal, "--model", model, "-o", os.path.join(out, "run")),
                     model, "/fingerprint/weights/type", '"full"', '"diagonal"', out_dir=out)


def case_model_renamed_skill():
    m = quick(sample("teacher_diagonal"))
    m["skills"][1]["name"] = "put"
    for c in m["checks"]:
        if c["type"] == "weight_rmse":
            c["columns"]["put"] = c["columns"].pop("place")
    renamed = write_json("renamed.json", m)
    expect_code(segue("validate", renamed), 0)  # the variant itself is fine
    out = fresh_dir("out")
    model = teacher_model()
    expect_bad_input(segue("run", renamed, "--model", model, "-o", os.path.join(out, "run")),
                     model, "/fingerprint/skills/1/name", '"place"', '"put"', out_dir=out)


def case_model_other_plugin():
    m = quick(sample("teacher_diagonal"))
    linear = sample("generated_diagonal")["skills"][0]
    m["skills"][0]["plugin"] = linear["plugin"]
    m["skills"][0]["config"] = linear["config"]
    other = write_json("other_plugin.json", m)
    expect_code(segue("validate", other), 0)
    out = fresh_dir("out")
    model = teacher_model()
    expect_bad_input(segue("run", other, "--model", model, "-o", os.path.join(out, "run")),
                     model, "/fingerprint/skills/0/plugin", "segue.ds_mlp", "segue.ds_linear", out_dir=out)


def case_model_not_a_model():
    out = fresh_dir("out")
    manifest = write_json("m.json", quick(sample("teacher_diagonal")))
    # a manifest is valid JSON but not a model
    expect_bad_input(segue("run", manifest, "--model", manifest, "-o", os.path.join(out, "run")),
                     manifest, "segue.model", out_dir=out)
    broken = os.path.join(WORK, "broken.model.json")
    with open(teacher_model()) as f:
        text = f.read()
    with open(broken, "w") as f:
        f.write(text[: len(text) // 2])  # a truncated file, as a non-atomic writer could leave
    expect_bad_input(segue("run", manifest, "--model", broken, "-o", os.path.join(out, "run")),
                     broken, "line ", out_dir=out)


# ---- cases: bad manifests ------------------------------------------------------------------------

def mutated(mutate, name="manifest.json"):
    m = quick(sample("teacher_diagonal"))
    mutate(m)
    return write_json(name, m)


def case_unknown_plugin():
    manifest = mutated(lambda m: m["skills"][0].update(plugin="segue.ds_mlpp"))
    expect_manifest_refused(manifest, manifest, "/skills/0/plugin", "segue.ds_mlpp",
                            "did you mean 'segue.ds_mlp'")


def case_binding_to_undeclared_quantity():
    manifest = mutated(lambda m: m["skills"][1]["bind"].update(position="wrist.positon"))
    expect_manifest_refused(manifest, manifest, "/skills/1/bind/position", "wrist.positon",
                            "did you mean 'wrist.position'")


def case_channel_dimension_mismatch():
    # ds_mlp's 2-D position onto the 6-D gripper quantity
    manifest = mutated(lambda m: m["skills"][0]["bind"].update(position="gripper.joints"))
    expect_manifest_refused(manifest, manifest, "/skills/0/bind/position", "gripper.joints",
                            "dimension 2", "dimension 6")


def case_channel_geometry_mismatch():
    # the unit-vector orientation channel onto a euclidean quantity of the same dimension
    manifest = mutated(lambda m: m["skills"][1]["bind"].update(orientation="wrist.position"))
    expect_manifest_refused(manifest, manifest, "/skills/1/bind/orientation", "unit_vector", "euclidean",
                            "wrist.position")


def case_bounds_errors_name_the_field():
    """/quantities/*/bounds: a wrong entry count, a non-number, lower above upper, a manifold quantity,
    an unknown key, and the closed form asked for a bounded training problem: one line each, exit 2."""
    def bounds(value, quantity="wrist.position"):
        return lambda m: m["quantities"][quantity].update(bounds=value)
    cases = [
        (bounds({"lower": [None]}), "/quantities/wrist.position/bounds/lower", "expected 2 entries"),
        (bounds({"lower": [None, "low"]}), "/quantities/wrist.position/bounds/lower/1",
         "a finite number or null"),
        (bounds({"lower": [0, 2], "upper": [None, 1]}), "/quantities/wrist.position/bounds",
         "component 1: lower bound 2 is above upper bound 1"),
        (bounds({"lower": [0, 0]}, "wrist.orientation"), "/quantities/wrist.orientation/bounds",
         "euclidean", "unit_vector"),
        (bounds({"lowr": [0, 0]}), "/quantities/wrist.position/bounds", "did you mean 'lower'"),
        (bounds({}), "/quantities/wrist.position/bounds", "lower"),
    ]
    for i, (mutate, *needles) in enumerate(cases):
        manifest = mutated(mutate, f"bounds{i}.json")
        expect_manifest_refused(manifest, manifest, *needles)
    def closed(m):
        m["quantities"]["wrist.position"]["bounds"] = {"lower": [None, -6.0]}
        m["training"]["solver"] = "closed_form"
    manifest = mutated(closed, "bounds_closed.json")
    expect_manifest_refused(manifest, manifest, "/training/solver", "no closed form")


def case_unknown_channel():
    def mutate(m):
        m["skills"][0]["bind"]["positon"] = m["skills"][0]["bind"].pop("position")
    manifest = mutated(mutate)
    expect_manifest_refused(manifest, manifest, "/skills/0/bind/positon", "did you mean 'position'")


def case_bind_pointer_is_escaped():
    """[bug] A bind key with a '/' is named by an RFC 6901 pointer ('/' spelled '~1'), as every other
    pointer the reader prints is."""
    manifest = mutated(lambda m: m["skills"][0]["bind"].update({"pos/x": "wrist.position"}))
    expect_manifest_refused(manifest, manifest, "/skills/0/bind/pos~1x", "'pos/x'")


def case_malformed_json():
    text = json.dumps(quick(sample("teacher_diagonal")), indent=2).splitlines()
    line = next(i for i, l in enumerate(text) if '"steps"' in l)
    text[line] = text[line].replace("400", "4OO")  # a letter O: not a number
    manifest = os.path.join(WORK, "manifest.json")
    with open(manifest, "w") as f:
        f.write("\n".join(text) + "\n")
    expect_manifest_refused(manifest, manifest, f"line {line + 1}:", "invalid JSON")


def case_unknown_manifest_key():
    manifest = mutated(lambda m: m.update(trainig=m.pop("training")))
    expect_manifest_refused(manifest, manifest, "/trainig", "did you mean 'training'")
    nested = mutated(lambda m: m["execution"].update(dtt=0.01), "nested.json")
    expect_manifest_refused(nested, nested, "/execution/dtt", "did you mean 'dt'")


def case_wrong_typed_field():
    manifest = mutated(lambda m: m["execution"].update(steps="400"))
    expect_manifest_refused(manifest, manifest, "/execution/steps", "expected an integer", "string")
    element = mutated(lambda m: m["execution"]["q0"].__setitem__(3, "0.0"), "element.json")
    expect_manifest_refused(element, element, "/execution/q0/3", "expected a number")


def case_missing_required_field():
    manifest = mutated(lambda m: m["execution"].pop("q0"))
    expect_manifest_refused(manifest, manifest, "/execution", "'q0'")
    skill = mutated(lambda m: m["skills"][2].pop("plugin"), "skill.json")
    expect_manifest_refused(skill, skill, "/skills/2", "'plugin'")


def case_robot_file_error():
    with open(os.path.join(ARGS.samples, "robots", "teacher.json")) as f:
        robot = json.load(f)
    robot["frames"]["wrist"] = "arm9"
    robot_file = write_json("robot.json", robot)
    manifest = mutated(lambda m: m.update(robot=robot_file))
    expect_manifest_refused(manifest, robot_file, "/frames/wrist", "arm9")
    missing = mutated(lambda m: m.update(robot=os.path.join(WORK, "no_robot.json")), "missing.json")
    expect_manifest_refused(missing, "no_robot.json", "cannot open")


def case_q0_size():
    manifest = mutated(lambda m: m["execution"]["q0"].pop())
    expect_manifest_refused(manifest, manifest, "/execution/q0", "9 values", "10 joints")


def case_relative_paths_resolve_against_manifest_folder():
    """The sample works from any working directory; a copy elsewhere does not find its files."""
    out = fresh_dir("out")
    here = os.getcwd()
    try:
        os.chdir(WORK)
        expect_code(segue("validate", os.path.join(ARGS.samples, "teacher_diagonal.json"), "--quiet"), 0)
    finally:
        os.chdir(here)
    copied = os.path.join(WORK, "copied.json")
    shutil.copy(os.path.join(ARGS.samples, "teacher_diagonal.json"), copied)
    expect_bad_input(segue("train", copied, "-o", os.path.join(out, "m.json")),
                     os.path.join(WORK, "robots", "teacher.json"), out_dir=out)


# ---- cases: plugins misbehaving at run time ------------------------------------------------------

def rogue_task():
    """A one-skill task on the rogue 'org.segue.rogue.follow' (3-D euclidean, target level) driving
    the left finger; its demonstration and model are made with the well-behaved build (rogue_none),
    which has the same id and version, so the model fits every rogue build."""
    none = os.path.join(ARGS.rogues, "librogue_none.so")
    q0 = sample("teacher_diagonal")["execution"]["q0"]
    m = {"format": "segue.task", "version": 1, "name": "rogue follow",
         "robot": os.path.join(ARGS.samples, "robots", "teacher.json"),
         "quantities": {"lf.joints": {"geometry": "euclidean", "dim": 3,
                                      "robot": {"joints": ["lf0", "lf1", "lf2"]}}},
         "skills": [{"name": "follow", "plugin": "org.segue.rogue.follow",
                     "config": {"goal": [1.0, -1.0, 0.5]}, "bind": {"position": "lf.joints"}}],
         "weights": {"type": "diagonal", "hidden": [4]},
         "training": {"demonstrations": [os.path.join(WORK, "rogue_demo.csv")],
                      "columns": {"phase": "s", "lf.joints": ["a", "b", "c"]}, "epochs": 20},
         "execution": {"steps": 50, "dt": 0.01, "gain": 0.05, "q0": q0}}
    manifest = write_json("rogue.json", m)
    profile = os.path.join(WORK, "profile.csv")
    with open(profile, "w") as f:
        f.write("s,w_follow\n0,1\n1,1\n")
    expect_code(segue("generate", manifest, "--profile", profile, "-o", os.path.join(WORK, "rogue_demo.csv"),
                      "--plugin-path", none, "--quiet"), 0)
    model = os.path.join(WORK, "rogue.model.json")
    expect_code(segue("train", manifest, "-o", model, "--plugin-path", none, "--quiet"), 0)
    result = segue("run", manifest, "--model", model, "-o", os.path.join(WORK, "run_none"),
                   "--plugin-path", none, "--json")
    expect_code(result, 0)
    return manifest, model


def case_plugin_nan_at_run_time():
    manifest, model = rogue_task()
    nan = os.path.join(ARGS.rogues, "librogue_nan.so")
    for how in ("--plugin-path", "SEGUE_PLUGIN_PATH"):
        out = os.path.join(WORK, "run_nan_" + how.strip("-"))
        if how == "--plugin-path":
            result = segue("run", manifest, "--model", model, "-o", out, "--plugin-path", nan, "--json")
        else:
            result = segue("run", manifest, "--model", model, "-o", out, "--json", env={"SEGUE_PLUGIN_PATH": nan})
        expect_code(result, 3)
        expect("'follow'" in result.stderr and "non-finite" in result.stderr,
               f"stderr does not name the skill and the non-finite output\n{result}")
        metrics = json.loads(result.stdout)
        expect(metrics["status"]["ok"] is False and "follow" in json.dumps(metrics["status"]),
               f"metrics do not name the failed skill\n{result}")
        # the rogue turns NaN for phase > 0.5: the run stops half way, never emitting a NaN command
        expect(0 < metrics["steps"] < 50, f"expected a run stopped half way\n{result}")
        with open(os.path.join(out, "trajectory.csv")) as f:
            rows = f.read().splitlines()
        expect(len(rows) == 1 + metrics["steps"], "trajectory.csv does not hold the completed steps")
        expect(all("nan" not in r.lower() for r in rows), "trajectory.csv holds a non-finite value")


def case_plugin_throw_at_run_time():
    """[bug] A skill throwing through the C ABI at run time: exit 3 naming the skill, not abort()."""
    manifest, model = rogue_task()
    throw = os.path.join(ARGS.rogues, "librogue_throw.so")
    result = segue("run", manifest, "--model", model, "-o", os.path.join(WORK, "run_throw"),
                   "--plugin-path", throw, "--quiet")
    expect_code(result, 3)
    expect("follow" in result.stderr, f"stderr does not name the skill\n{result}")


# ---- cases: determinism and portability ----------------------------------------------------------

def case_train_is_deterministic():
    manifest = write_json("teacher.json", quick(sample("teacher_diagonal")))
    paths = [os.path.join(WORK, n) for n in ("a.json", "b.json", "c.json", "d.json")]
    for path, seed in zip(paths, (7, 7, 8, None)):
        extra = [] if seed is None else ["--seed", seed]
        expect_code(segue("train", manifest, "-o", path, "--quiet", *extra), 0)
    expect(filecmp.cmp(paths[0], paths[1], shallow=False), "the same seed gave different model files")
    expect(not filecmp.cmp(paths[0], paths[2], shallow=False), "seeds 7 and 8 gave the same model file")
    with open(paths[0]) as f:
        a = json.load(f)
    with open(paths[2]) as f:
        c = json.load(f)
    with open(paths[3]) as f:
        d = json.load(f)
    expect(a["training"]["seed"] == 7 and c["training"]["seed"] == 8 and d["training"]["seed"] == 0,
           "the model file does not record the seed used")
    expect(a["weights"] != c["weights"], "seeds 7 and 8 gave the same weights")
    # overwriting an existing model replaces it whole
    expect_code(segue("train", manifest, "-o", paths[0], "--quiet", "--seed", 8), 0)
    expect(filecmp.cmp(paths[0], paths[2], shallow=False), "retraining over a model file did not replace it")
    expect(sorted(os.listdir(WORK)) == sorted(["teacher.json", "a.json", "b.json", "c.json", "d.json"]),
           f"stray files after training: {sorted(os.listdir(WORK))}")


def case_checks_in_another_setup():
    """With --variables making another set-up than the demonstration's, path_rmse is skipped with its
    reason (metrics.json "skipped", the printed line), not failed; joint_limit_margin and
    self_distance apply."""
    m = sample("teacher_diagonal")
    m["variables"] = {"q0": m["execution"]["q0"]}
    m["execution"]["q0"] = "$q0"
    m["checks"].append({"name": "limit_margin", "type": "joint_limit_margin", "min": 0.01})
    m["checks"].append({"name": "self", "type": "self_distance"})
    manifest = write_json("setups.json", m)
    model = teacher_model()
    q0 = list(m["variables"]["q0"])
    q0[0] += 0.4
    other = write_json("other_setup.json", {"q0": q0})
    for variables, skipped in ((None, False), (other, True)):
        out = os.path.join(WORK, "run_other" if skipped else "run_same")
        extra = ["--variables", variables] if variables else []
        run = segue("run", manifest, "--model", model, "-o", out, *extra)
        expect(run.code in (0, 1), f"run failed\n{run}")
        with open(os.path.join(out, "metrics.json")) as f:
            checks = json.load(f)["checks"]
        path = checks["path_rmse_vs_demo"]
        expect(("skipped" in path) == skipped, f"path_rmse skipped: {path}")
        expect(checks["limit_margin"]["value"] > 0.01 and checks["limit_margin"]["pass"]
               and "skipped" not in checks["limit_margin"], f"joint_limit_margin: {checks['limit_margin']}")
        # (0 for the sample: its planar arm, like the paper's, passes through itself, arm0 across arm3)
        expect(checks["self"]["value"] is not None and checks["self"]["value"] >= 0, f"self_distance: {checks['self']}")
        if skipped:
            expect(path["pass"] and "'q0'" in path["skipped"] and "demonstration 0" in path["skipped"],
                   f"path_rmse in another set-up: {path}")
            line = next((l for l in run.stdout.splitlines() if "path_rmse_vs_demo" in l), "")
            expect("skipped: the run's set-up is not demonstration 0's" in line, f"printed line\n{run}")


def case_model_portable_to_student():
    model = teacher_model()
    student = write_json("student.json", sample("student_diagonal"))
    out = os.path.join(WORK, "student_run")
    result = segue("run", student, "--model", model, "-o", out, "--json")
    expect(result.code in (0, 1), f"the teacher's model should be accepted by the student\n{result}")
    metrics = json.loads(result.stdout)
    expect(metrics["status"]["ok"] and metrics["steps"] == 400, f"expected 400 steps\n{result}")
    # same W(s) on both robots: the teacher's and the student's runs blend with the same weights
    teacher = write_json("teacher_run.json", quick(sample("teacher_diagonal")))
    expect(segue("run", teacher, "--model", model, "-o", os.path.join(WORK, "teacher_run")).code in (0, 1),
           "the teacher run failed")
    t_rows = read_csv_lines(os.path.join(WORK, "teacher_run", "trajectory.csv"))
    s_rows = read_csv_lines(os.path.join(out, "trajectory.csv"))
    t_header, s_header = t_rows[0].split(","), s_rows[0].split(",")
    for skill in ("pick", "place", "close", "open"):
        ti, si = t_header.index("w_" + skill), s_header.index("w_" + skill)
        for t in (0, 150, 399):
            tv, sv = float(t_rows[1 + t].split(",")[ti]), float(s_rows[1 + t].split(",")[si])
            expect(abs(tv - sv) < 1e-12, f"w_{skill} at step {t}: teacher {tv}, student {sv}")


# ---- cases: --json outputs -----------------------------------------------------------------------

def case_json_outputs():
    manifest = write_json("teacher.json", quick(sample("teacher_diagonal")))
    model = os.path.join(WORK, "m.json")
    train = segue("train", manifest, "-o", model, "--json")
    expect_code(train, 0)
    expect(train.stdout.count("\n") == 1, f"train --json: expected one line\n{train}")
    t = json.loads(train.stdout)
    for key in ("train_seconds", "epochs", "final_loss"):
        expect(key in t, f"train --json lacks {key}\n{train}")
    expect(t["epochs"] == 200 and t["train_seconds"] > 0 and t["final_loss"] > 0, f"train --json values\n{train}")
    expect(train.stderr == "", f"train --json: nothing on stderr\n{train}")

    out = os.path.join(WORK, "run")
    run = segue("run", manifest, "--model", model, "-o", out, "--json")
    expect(run.code in (0, 1), f"run failed\n{run}")
    expect(run.stdout.count("\n") == 1, f"run --json: expected one line\n{run}")
    r = json.loads(run.stdout)
    expect(r["steps"] == 400, f"run --json steps\n{run}")
    with open(os.path.join(out, "metrics.json")) as f:
        expect(json.load(f) == r, "run --json differs from metrics.json")
    names = [c["name"] for c in sample("teacher_diagonal")["checks"]]
    expect(list(r["checks"]) == names, f"checks {list(r['checks'])}, manifest order {names}")
    for name, c in r["checks"].items():
        expect(set(c) == {"value", "bound", "pass"}, f"check {name}: keys {sorted(c)}")
        expect(isinstance(c["pass"], bool), f"check {name}: pass is not a boolean")
        if c["bound"] is not None and c["value"] is not None:
            expect(c["pass"] == (c["value"] <= c["bound"]), f"check {name}: pass disagrees with value <= bound")
    expect(r["checks"]["grasp_at_pick"]["bound"] == 0.1, "final_within/grasp bound defaults to the tolerance")
    expect(r["checks"]["place_distance"]["bound"] is None, "a check without max has bound null")
    # exit code 1 exactly when a check fails
    expect(run.code == (0 if all(c["pass"] for c in r["checks"].values()) else 1), f"run exit code\n{run}")

    bench = segue("bench", manifest, "--model", model, "--steps", 2000, "--json")
    expect_code(bench, 0)
    expect(bench.stdout.count("\n") == 1, f"bench --json: expected one line\n{bench}")
    b = json.loads(bench.stdout)
    for key in ("step_us_median", "step_us_p99", "step_us_max", "allocations_per_step"):
        expect(isinstance(b.get(key), (int, float)), f"bench --json lacks {key}\n{bench}")
    expect(0 < b["step_us_median"] <= b["step_us_p99"] <= b["step_us_max"], f"bench percentiles\n{bench}")
    expect(b["allocations_per_step"] == 0, f"the teacher's control step allocates\n{bench}")

    validate = segue("validate", manifest, "--json")
    expect_code(validate, 0)
    v = json.loads(validate.stdout)
    expect(v["valid"] is True and v["skills"] == 4 and v["quantities"] == 3 and v["samples"] == 400 - 1
           and v["groups"] == 2, f"validate --json\n{validate}")


def case_generate_reproduces_sample():
    out = fresh_dir("out")
    generated = os.path.join(out, "generated_demo.csv")
    result = segue("generate", os.path.join(ARGS.samples, "generated_diagonal.json"),
                   "--profile", os.path.join(ARGS.samples, "data", "demo_single.csv"), "-o", generated, "--quiet")
    expect_code(result, 0)
    expect(filecmp.cmp(generated, os.path.join(ARGS.samples, "data", "generated_demo.csv"), shallow=False),
           "segue generate does not reproduce data/generated_demo.csv byte for byte")
    # a bad profile is bad input and writes nothing
    profile = write_demo("profile.csv", ["s,w_pick,w_place,w_close", "0,1,0,0", "1,0,1,1"])
    shutil.rmtree(out)
    out = fresh_dir("out")
    expect_bad_input(segue("generate", os.path.join(ARGS.samples, "generated_diagonal.json"),
                           "--profile", profile, "-o", os.path.join(out, "d.csv")),
                     profile, "w_open", out_dir=out)
    # a profile too short to interpolate (this used to read out of bounds, or crash when empty)
    for rows in ([], ["0.5,1,0,0,1"]):
        short = write_demo("short.csv", ["s,w_pick,w_place,w_close,w_open", *rows])
        expect_bad_input(segue("generate", os.path.join(ARGS.samples, "generated_diagonal.json"),
                               "--profile", short, "-o", os.path.join(out, "d.csv")),
                         short, "at least 2", out_dir=out)


# ---- cases: the sample's targets, end to end (slow) ----------------------------------------------

# ---- inputs that got a wrong exit code or a misleading message (issue: a host that survives) ----

def case_non_utf8_folder():
    """A manifest in a folder whose name is not UTF-8 (bytes 0xFF 0xFE): validated, trained and run
    like any other (it was an internal error, exit 1, when metrics.json recorded the path)."""
    folder = os.path.join(os.fsencode(WORK), b"set-up \xff\xfe")
    os.makedirs(folder)
    manifest = os.path.join(folder, b"task.json")
    with open(manifest, "w") as f:
        json.dump(quick(sample("teacher_diagonal"), 20), f)
    model = os.path.join(folder, b"model.json")
    out = os.path.join(folder, b"run")
    for argv in (["validate", manifest], ["train", manifest, "-o", model, "--quiet"],
                 ["run", manifest, "--model", model, "-o", out, "--quiet"],
                 ["run", manifest, "--model", model, "-o", out, "--json"]):
        proc = subprocess.run([ARGS.segue, *argv], capture_output=True, timeout=300)
        expect(proc.returncode in (0, 1) and b"internal error" not in proc.stderr,
               f"segue {argv[0]} in a non-UTF-8 folder: exit {proc.returncode}\n{proc.stderr[-2000:]!r}")
    expect(os.path.isfile(os.path.join(out, b"metrics.json")), "no metrics.json written")


def case_broken_pipe():
    """The reader of --json output closes the pipe before reading: the command ends quietly with
    its own exit code (it was killed by SIGPIPE, 141)."""
    read_end, write_end = os.pipe()
    os.close(read_end)  # every write to the pipe now fails with EPIPE
    for argv in (["plugins", "--json"], ["validate", write_json("m.json", sample("teacher_diagonal")), "--json"]):
        proc = subprocess.run([ARGS.segue, *argv], stdout=write_end, stderr=subprocess.PIPE,
                              timeout=120)
        expect(proc.returncode == 0, f"segue {' '.join(argv)} into a closed pipe: exit "
                                     f"{proc.returncode}\n{proc.stderr.decode()[-2000:]}")
        expect(b"error" not in proc.stderr, f"segue {argv[0]}: {proc.stderr.decode()}")
    os.close(write_end)


def case_steps_beyond_memory():
    """10^9 steps cannot be held in memory: refused before the run with exit 2 naming
    /execution/steps (it was bad_alloc, exit 1); `segue bench --steps 10^9` grew its memory without
    bound (every step's time was kept): its memory no longer grows with the steps."""
    m = quick(sample("teacher_diagonal"), 20)
    model = teacher_model(20)
    m["execution"]["steps"] = 10**9
    manifest = write_json("huge_steps.json", m)
    out = os.path.join(WORK, "run")
    r = segue("run", manifest, "--model", model, "-o", out)
    expect_bad_input(r, "/execution/steps", "memory")
    expect(not os.path.exists(out), "run folder written")
    bench = write_json("bench.json", quick(sample("teacher_diagonal"), 20))
    r = segue("bench", bench, "--model", model, "--steps", str(10**10))
    expect_bad_input(r, "--steps", "at most")
    # `segue bench` keeps a histogram of the step times, not every time: 10x the steps, the same
    # memory (it kept 8 bytes per step, twice: 3.2 MB more for 200 000 steps).
    peak = {}
    for steps in (20000, 200000):
        # A fresh process per count, whose only child is the bench: its peak is the bench's.
        proc = subprocess.run([sys.executable, "-c",
                               "import resource, subprocess, sys\n"
                               "code = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL).returncode\n"
                               "print(code, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)",
                               ARGS.segue, "bench", bench, "--model", model, "--steps", str(steps)],
                              capture_output=True, text=True, timeout=600)
        code, kib = proc.stdout.split()
        expect(code == "0", f"bench --steps {steps}: exit {code}\n{proc.stderr[-2000:]}")
        peak[steps] = int(kib)
    grew = peak[200000] - peak[20000]
    expect(grew < 1536, f"bench's peak memory grew by {grew} KiB from 20 000 to 200 000 steps")


def case_dt_beyond_a_control_period():
    """dt 1e308 was accepted and wrote inf into the trajectory."""
    m = quick(sample("teacher_diagonal"), 20)
    m["execution"]["dt"] = 1e308
    expect_manifest_refused(write_json("dt.json", m), "/execution/dt", "(0, 1]")


def case_variables_type_error_names_the_file():
    """A value of the wrong type in a --variables file is an error naming that file and the
    variable, not only the manifest's field."""
    m = quick(sample("teacher_diagonal"), 20)
    m["variables"] = {"pick_goal": m["skills"][0]["config"]["goal"], "steps": 50}
    m["skills"][0]["config"]["goal"] = "$pick_goal"
    m["execution"]["steps"] = "$steps"
    manifest = write_json("vars.json", m)
    model = teacher_model(20)
    for name, value, needle in (("steps", "fifty", "/execution/steps"),
                                ("pick_goal", "north", "/skills/0/config")):
        variables = write_json(f"set_{name}.json", {name: value})
        for argv in (["validate", manifest], ["run", manifest, "--model", model, "-o",
                                               os.path.join(WORK, "out")]):
            r = segue(*argv, "--variables", variables)
            expect_bad_input(r, manifest, needle, f"variable '{name}' of {variables}")


def case_demo_line_ends_and_signs():
    """A demonstration with CR-only line ends (old spreadsheet programs) and '+' signs trains the
    same model as the plain file; a tab-separated one is refused with a message saying so."""
    lines = demo_lines()
    plain = write_demo("plain.csv", lines)
    cr_only = os.path.join(WORK, "cr_only.csv")
    with open(cr_only, "w", newline="") as f:
        f.write("\r".join(lines) + "\r")
    header, rows = lines[0], lines[1:]
    signed = write_demo("signed.csv", [header] + [",".join(v if v.startswith("-") else "+" + v
                                                           for v in row.split(",")) for row in rows])
    models = []
    for demo in (plain, cr_only, signed):
        m = quick(sample("teacher_diagonal"), 20)
        m["training"]["demonstrations"] = [demo]
        model = os.path.join(WORK, os.path.basename(demo) + ".model.json")
        r = segue("train", write_json(os.path.basename(demo) + ".json", m), "-o", model, "--quiet")
        expect_code(r, 0)
        with open(model) as f:
            models.append(json.load(f)["weights"])
    expect(models[0] == models[1] == models[2], "the three spellings trained different models")
    tabs = write_demo("tabs.csv", [line.replace(",", "\t") for line in lines])
    m = quick(sample("teacher_diagonal"), 20)
    m["training"]["demonstrations"] = [tabs]
    r = segue("train", write_json("tabs.json", m), "-o", os.path.join(WORK, "tabs.model.json"))
    expect_bad_input(r, tabs, "line 1", "separated by tabs")


def case_messages_name_the_fix():
    """Messages that pointed the wrong way: `run` without --model says --manual exists; an unknown
    joint lists the robot's joints; gripper targets of different sizes name both targets (the
    shorter 'close' blamed 'open')."""
    m = quick(sample("teacher_diagonal"), 20)
    r = segue("run", write_json("m.json", m), "-o", os.path.join(WORK, "out"))
    expect_bad_input(r, "missing --model MODEL", "--manual")
    j = copy.deepcopy(m)
    j["quantities"]["gripper.joints"]["robot"]["joints"][0] = "lf9"
    expect_bad_input(segue("validate", write_json("joint.json", j)), "'lf9' is not a joint",
                     "joints: arm0, arm1")
    g = copy.deepcopy(m)
    gripper = next(s for s in g["skills"] if s["plugin"] == "segue.gripper")
    gripper["config"]["targets"]["close"] = gripper["config"]["targets"]["close"][:5]
    expect_bad_input(segue("validate", write_json("grip.json", g)), "'targets.open': has 6 joint values",
                     "'close' has 5")


def train_and_run(name, seed, model_from=None, tag=""):
    """Trains `name` (or reuses model_from) with the sample's settings and runs it; returns
    (checks, model path)."""
    manifest = write_json(name + ".json", sample(name))
    model = model_from
    if model is None:
        model = os.path.join(WORK, f"{name}{tag}.seed{seed}.model.json")
        expect_code(segue("train", manifest, "-o", model, "--seed", seed, "--quiet"), 0)
    result = segue("run", manifest, "--model", model, "-o", os.path.join(WORK, f"{name}{tag}.seed{seed}"),
                   "--json")
    expect(result.code in (0, 1), f"{name} seed {seed}: run failed\n{result}")
    metrics = json.loads(result.stdout)
    expect(metrics["status"]["ok"], f"{name} seed {seed}: the run stopped\n{result}")
    return {k: v["value"] for k, v in metrics["checks"].items()}, {k: v["pass"] for k, v in
                                                                   metrics["checks"].items()}, model


def at_most(values, key, bound, what):
    expect(values[key] is not None and values[key] <= bound, f"{what}: {key} = {values[key]}, target <= {bound}")


def case_e2e_teacher_diagonal():
    seed0_model = None
    for seed in range(5):
        v, passed, model = train_and_run("teacher_diagonal", seed)
        what = f"teacher_diagonal seed {seed}"
        at_most(v, "pick_distance", 0.0126, what)
        at_most(v, "weight_rmse_vs_teacher", 0.12, what)
        at_most(v, "path_rmse_vs_demo", 4.77, what)
        expect(passed["release_at_end"], f"{what}: release_at_end failed ({v['release_at_end']})")
        # grasp_at_pick fails honestly with the reference's pick DS (closest approach ≈ step 96, the
        # demonstrated closing at 150–185): deliberately not asserted.
        if seed == 0:
            seed0_model = model
    v, _, _ = train_and_run("student_diagonal", 0, model_from=seed0_model)
    at_most(v, "pick_distance", 0.022, "student_diagonal (teacher model, seed 0)")
    at_most(v, "place_distance", 1.47, "student_diagonal (teacher model, seed 0)")


def fitted_seed(seed):
    """teacher_fitted (the pick and place DS fitted by segue fit, samples/pick_and_place/fit_skills.sh)
    trained with `seed`, then student_fitted with that model: every bounded check of both must pass,
    grasp_at_pick included (it fails with the reference's networks, case_e2e_teacher_diagonal)."""
    v, passed, model = train_and_run("teacher_fitted", seed)
    what = f"teacher_fitted seed {seed}"
    failed = [k for k, ok in passed.items() if not ok]
    expect(not failed, f"{what}: {failed} failed: {v}")
    expect(passed["grasp_at_pick"], f"{what}: grasp_at_pick failed ({v['grasp_at_pick']})")
    s, passed, _ = train_and_run("student_fitted", seed, model_from=model)
    what = f"student_fitted (teacher_fitted model, seed {seed})"
    failed = [k for k, ok in passed.items() if not ok]
    expect(not failed, f"{what}: {failed} failed: {s}")
    at_most(s, "pick_distance", 0.05, what)
    at_most(s, "place_distance", 0.1, what)
    print(f"seed {seed}: teacher {v}\n        student {s}")


def case_fitted_skills_one_seed():
    fitted_seed(0)


def case_e2e_teacher_fitted():
    for seed in range(5):
        fitted_seed(seed)


def case_e2e_teacher_full():
    good, report = 0, []
    for seed in range(5):
        full, _, _ = train_and_run("teacher_full", seed)
        diagonal, _, _ = train_and_run("teacher_diagonal", seed)
        ok = (full["pick_distance"] <= 0.05 and full["place_orientation_error_deg"] <= 5
              and full["path_rmse_vs_demo"] < diagonal["path_rmse_vs_demo"])
        good += ok
        report.append(f"seed {seed}: pick {full['pick_distance']:.4g} ori {full['place_orientation_error_deg']:.4g}"
                      f" path {full['path_rmse_vs_demo']:.4g} (diagonal {diagonal['path_rmse_vs_demo']:.4g})"
                      f" {'ok' if ok else 'MISSED'}")
    expect(good >= 4, "teacher_full met its targets in fewer than 4 of 5 seeds:\n" + "\n".join(report))
    print("\n".join(report))


def case_e2e_generated():
    for seed in range(5):
        v, passed, model = train_and_run("generated_diagonal", seed)
        what = f"generated_diagonal seed {seed}"
        at_most(v, "weight_rmse_vs_teacher", 0.03, what)
        at_most(v, "path_rmse_vs_demo", 0.1, what)
        at_most(v, "place_orientation_error_deg", 2, what)
        expect(passed["grasp_at_pick"] and passed["release_at_end"], f"{what}: grasp/release failed: {v}")
        s, _, _ = train_and_run("generated_student", seed, model_from=model)
        what = f"generated_student (generated model, seed {seed})"
        at_most(s, "pick_distance", 0.05, what)
        at_most(s, "place_distance", 0.1, what)


def main():
    global ARGS, WORK
    parser = argparse.ArgumentParser()
    parser.add_argument("--segue", required=True)
    parser.add_argument("--samples", required=True)
    parser.add_argument("--rogues", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("case")
    ARGS = parser.parse_args()
    ARGS.samples = os.path.abspath(ARGS.samples)
    ARGS.segue = os.path.abspath(ARGS.segue)
    case = globals().get("case_" + ARGS.case)
    if case is None:
        print(f"cli_test.py: no case '{ARGS.case}'", file=sys.stderr)
        return 2
    os.makedirs(ARGS.work, exist_ok=True)
    WORK = tempfile.mkdtemp(prefix=ARGS.case + ".", dir=ARGS.work)
    try:
        case()
    except Failure as failure:
        print(f"FAILED {ARGS.case}: {failure}\n(work folder kept: {WORK})", file=sys.stderr)
        return 1
    shutil.rmtree(WORK)
    print(f"passed {ARGS.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
