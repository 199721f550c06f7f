#!/usr/bin/env python3
"""The catalogue of malformed inputs (tests/catalogue/catalogue.json) against the real `segue` CLI.

usage: run_catalogue.py --segue BIN --source-dir DIR --work DIR [--schema SCHEMA] [--record] [NAME...]

Every entry is one bad file: a task manifest, a demonstration CSV, a robot description, a skill's
network file, a model file or a joint recording (`segue demo`). The command that reads it must exit 2 with exactly one line on stderr,
equal to the entry's "stderr" (or matching its "stderr_regex"), and leave nothing in its output
folder. Where a manifest is JSON that Python reads, docs/manifest.schema.json (Debian's
python3-jsonschema, an independent oracle) must agree with the entry's "schema" verdict; text that is
not JSON must be refused by Python's json module too. Files too big to commit (100 MB) and
directories are made here, in the work folder. --record prints the observed lines as catalogue text
(for writing new entries; review before committing). Exit 0 pass, 1 fail."""
import argparse
import copy
import json
import os
import re
import shutil
import subprocess
import sys

HUGE = 100 * 1024 * 1024  # the 100 MB inputs

ARGS = None


def tokens(pointer):
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]


def set_pointer(doc, pointer, value):
    *path, last = tokens(pointer)
    node = doc
    for t in path:
        node = node[int(t)] if isinstance(node, list) else node[t]
    node[int(last) if isinstance(node, list) else last] = value


def absolutize(manifest, folder):
    """Relative paths of a manifest made absolute, so that a copy in the work folder reads the same
    files (the convention of docs/manifest.md: /robot, demonstrations, config keys ending in _file)."""
    def fix(path):
        return path if os.path.isabs(path) else os.path.normpath(os.path.join(folder, path))

    def fix_file_keys(node):
        if isinstance(node, dict):
            for key, value in node.items():
                if isinstance(value, str) and key.endswith("_file") and len(key) > 5:
                    node[key] = fix(value)
                else:
                    fix_file_keys(value)
        elif isinstance(node, list):
            for value in node:
                fix_file_keys(value)

    manifest["robot"] = fix(manifest["robot"])
    for skill in manifest["skills"]:
        fix_file_keys(skill.get("config", {}))
    manifest["training"]["demonstrations"] = [fix(d) for d in manifest["training"]["demonstrations"]]
    return manifest


def strict_json(data):
    """Python's reading of the bytes as JSON (UTF-8, no BOM, no NaN/Infinity), or None."""
    def no_constant(name):
        raise ValueError(f"{name} is not JSON")
    try:
        return json.loads(data.decode("utf-8"), parse_constant=no_constant)
    except (UnicodeDecodeError, ValueError):
        return None


def segue(*argv):
    env = dict(os.environ)
    env.pop("SEGUE_PLUGIN_PATH", None)  # the bundled plugins only
    proc = subprocess.run([ARGS.segue, *argv], capture_output=True, env=env, timeout=600)
    return proc.returncode, proc.stdout.decode("utf-8", "replace"), proc.stderr.decode("utf-8", "replace")


class Context:
    def __init__(self, work, files, base_path):
        self.work, self.files, self.base_path = work, files, base_path
        self.base = absolutize(json.load(open(base_path)), os.path.dirname(base_path))
        self.base_abs = os.path.join(work, "_base", "base.json")
        self.model = os.path.join(work, "_base", "model.json")


def prepare_base(ctx, failures):
    os.makedirs(os.path.dirname(ctx.base_abs), exist_ok=True)
    with open(ctx.base_abs, "w") as f:
        json.dump(ctx.base, f, indent=1)
    code, _, err = segue("train", ctx.base_abs, "-o", ctx.model, "--quiet")
    if code != 0:
        failures.append(f"the catalogue's base manifest does not train (exit {code}): {err.strip()}")
        return False
    return True


def from_model(ctx, how, path):
    """A model input made from the model trained on the base manifest (so its fingerprint matches)."""
    text = open(ctx.model).read()
    if how == "truncate":
        data = text[: len(text) // 2]
    elif "set" in how:
        model = json.loads(text)
        for pointer, value in how["set"].items():
            set_pointer(model, pointer, value)
        data = json.dumps(model, indent=1)
    elif "first_number_in" in how:
        model = json.loads(text)
        node = model
        for t in tokens(how["first_number_in"]):
            node = node[int(t)] if isinstance(node, list) else node[t]
        while isinstance(node[0], list):
            node = node[0]
        node[0] = "@SENTINEL@"
        data = json.dumps(model, indent=1).replace('"@SENTINEL@"', how["text"], 1)
    elif "append_key" in how:
        end = text.rindex("}")
        data = text[:end] + "," + how["append_key"] + "\n" + text[end:]
    else:
        raise ValueError(f"unknown model edit {how}")
    with open(path, "w") as f:
        f.write(data)


def make_input(ctx, entry, folder):
    """The path of the entry's bad file: the committed one, or one made here."""
    if "file" in entry:
        return os.path.join(os.path.dirname(ctx.files), entry["file"])
    how = entry["generate"]
    if how == "missing":
        return os.path.join(folder, "does_not_exist" + (".csv" if entry["kind"] in ("csv", "recording") else ".json"))
    if how == "dev_zero":
        return "/dev/zero"
    if how == "directory":
        path = os.path.join(folder, "a_directory" + (".csv" if entry["kind"] == "csv" else ".json"))
        os.makedirs(path, exist_ok=True)
        return path
    if how == "huge_manifest":
        path = os.path.join(folder, "huge.json")
        with open(path, "w") as f:
            f.write('{\n "description": "' + "x" * HUGE + '",\n')
            f.write(' "robto": "robots/teacher.json"\n}\n')
        return path
    if how == "huge_csv":
        path = os.path.join(folder, "huge.csv")
        header = "s,x,y,ori_x,ori_y,q_lf0,q_lf1,q_lf2,q_rf0,q_rf1,q_rf2"
        with open(path, "w") as f:
            f.write(header + "\n")
            f.write("1" + "0" * HUGE + ",0,0,0,0,0,0,0,0,0,0\n")
        return path
    if isinstance(how, dict) and "from_model" in how:
        path = os.path.join(folder, "model.json")
        from_model(ctx, how["from_model"], path)
        return path
    raise ValueError(f"{entry['name']}: unknown generate {how!r}")


WRAP = {"csv": "/training/demonstrations", "robot": "/robot", "network": "/skills/0/config/network_file"}


def run_entry(ctx, entry, validator, failures):
    name = entry["name"]
    folder = os.path.join(ctx.work, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    out = os.path.join(folder, "out")
    os.makedirs(out)
    path = make_input(ctx, entry, folder)
    kind = entry["kind"]
    manifest = path
    if kind in WRAP:
        wrapper = copy.deepcopy(ctx.base)
        set_pointer(wrapper, WRAP[kind], [path] if kind == "csv" else path)
        manifest = os.path.join(folder, "manifest.json")
        with open(manifest, "w") as f:
            json.dump(wrapper, f, indent=1)
    if kind == "model":
        argv = ["run", ctx.base_abs, "--model", path, "-o", os.path.join(out, "run")]
    elif kind == "recording":  # a joint recording made into a demonstration of the base task
        argv = ["demo", ctx.base_abs, path, "-o", os.path.join(out, "demo.csv")]
    else:
        argv = ["train", manifest, "-o", os.path.join(out, "model.json")]
    code, stdout, stderr = segue(*argv)
    subst = [("{file}", path), ("{manifest}", manifest), ("{work}", ctx.work), ("{base}", ctx.base_abs),
             ("{samples}", os.path.join(ARGS.source_dir, "samples", "pick_and_place")),
             ("{files}", ctx.files)]
    line = stderr[:-1] if stderr.endswith("\n") else stderr
    problems = []
    if ARGS.record:
        shown = line
        for key, value in subst:
            shown = shown.replace(value, key)
        print(json.dumps({"name": name, "code": code, "stderr": shown}, ensure_ascii=False)[:600])
    if code != 2:
        problems.append(f"exit {code}, expected 2")
    if "\n" in line or not stderr.endswith("\n"):
        problems.append(f"expected exactly one line on stderr, got {stderr.count(chr(10))}")
    if "stderr" in entry:
        expected = entry["stderr"]
        for key, value in subst:
            expected = expected.replace(key, value)
        if line != expected:
            problems.append(f"stderr differs\n    expected: {expected[:400]}\n    got:      {line[:400]}")
    elif "stderr_regex" in entry:
        pattern = entry["stderr_regex"]
        for key, value in subst:
            pattern = pattern.replace(key, re.escape(value))
        if not re.fullmatch(pattern, line):
            problems.append(f"stderr does not match {pattern[:300]}\n    got: {line[:400]}")
    else:
        problems.append("the entry has neither stderr nor stderr_regex")
    left = sorted(os.listdir(out))
    if left:
        problems.append(f"output left behind in {out}: {left}")

    # the schema oracle
    if kind == "manifest" and os.path.isfile(path) and os.path.getsize(path) < HUGE:
        doc = strict_json(open(path, "rb").read())
        verdict = entry.get("schema")
        if verdict is None:
            if doc is not None:
                problems.append("Python's json reads this file: give the entry a schema verdict")
        elif verdict != "n/a":
            if doc is None:
                problems.append(f"schema verdict '{verdict}' but Python's json cannot read the file")
            else:
                errors = list(validator.iter_errors(doc)) if validator else []
                got = "invalid" if errors else "valid"
                if validator and got != verdict:
                    problems.append(f"docs/manifest.schema.json says {got}, the catalogue says {verdict}"
                                    + (f" ({errors[0].message[:200]})" if errors else ""))
    elif kind in WRAP and validator:
        errors = list(validator.iter_errors(json.load(open(manifest))))
        if errors:
            problems.append(f"the wrapping manifest is not schema-valid: {errors[0].message[:200]}")
    for p in problems:
        failures.append(f"{name}: {p}")
    status = "ok  " if not problems else "FAIL"
    print(f"{status} {name:<36} exit {code}  {line[:150]}")
    # the 100 MB inputs are not kept
    if "generate" in entry and entry["generate"] in ("huge_manifest", "huge_csv"):
        os.remove(path)


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--segue", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--schema")
    ap.add_argument("--record", action="store_true")
    ap.add_argument("names", nargs="*")
    ARGS = ap.parse_args()
    ARGS.source_dir = os.path.abspath(ARGS.source_dir)
    here = os.path.join(ARGS.source_dir, "tests", "catalogue")
    catalogue = json.load(open(os.path.join(here, "catalogue.json")))
    validator = None
    if ARGS.schema:
        try:
            import jsonschema
        except ImportError:
            sys.exit("run_catalogue: python3-jsonschema is missing (Debian: apt-get install "
                     "python3-jsonschema, or run .ci/bootstrap)")
        validator = jsonschema.Draft7Validator(json.load(open(ARGS.schema)))
    work = os.path.abspath(ARGS.work)
    os.makedirs(work, exist_ok=True)
    ctx = Context(work, os.path.join(here, "files"), os.path.join(here, "files", "base.json"))
    failures = []
    names = [e["name"] for e in catalogue["entries"]]
    if len(names) != len(set(names)):
        failures.append("two catalogue entries share a name")
    if prepare_base(ctx, failures):
        for entry in catalogue["entries"]:
            if not ARGS.names or entry["name"] in ARGS.names:
                run_entry(ctx, entry, validator, failures)
    print(f"{len(catalogue['entries'])} catalogue entries, {len(failures)} failures")
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
