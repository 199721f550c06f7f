"""Checks docs/manifest.schema.json against `segue validate`, with Debian's python3-jsonschema as the
independent oracle: every sample task manifest passes both, every catalogue entry is rejected by both.

usage: check_manifests.py --segue BIN --schema SCHEMA --source-dir DIR --catalogue FILE --work DIR
                          [--plugin-path P]...
A missing jsonschema module is a failure, not a skip: the oracle is the point of the test."""
import argparse
import copy
import glob
import json
import os
import re
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    sys.exit("check_manifests: python3-jsonschema is missing (Debian: apt-get install python3-jsonschema, "
             "or run .ci/bootstrap)")


def is_task_manifest(doc):
    return isinstance(doc, dict) and (doc.get("format") == "segue.task" or "skills" in doc)


def absolutize(doc, folder):
    """Relative paths of a manifest made absolute, so that a copy elsewhere reads the same files."""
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

    if isinstance(doc.get("robot"), str):
        doc["robot"] = fix(doc["robot"])
    for skill in doc.get("skills", []):
        fix_file_keys(skill.get("config", {}))
    demos = doc.get("training", {}).get("demonstrations", [])
    for i, demo in enumerate(demos):
        if isinstance(demo, str):
            demos[i] = fix(demo)
        elif isinstance(demo, dict) and isinstance(demo.get("file"), str):
            demo["file"] = fix(demo["file"])
    return doc


def tokens(pointer):
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]


def parent_of(doc, pointer):
    *path, last = tokens(pointer)
    node = doc
    for t in path:
        node = node[int(t)] if isinstance(node, list) else node[t]
    return node, (int(last) if isinstance(node, list) else last)


def apply_edits(doc, entry):
    doc = copy.deepcopy(doc)
    for pointer in entry.get("remove", []):
        node, key = parent_of(doc, pointer)
        del node[key]
    for pointer, value in entry.get("set", {}).items():
        node, key = parent_of(doc, pointer)
        node[key] = value
    return doc


def closed_key_sets(node, found):
    """The property names of every schema object that rejects unknown keys."""
    if isinstance(node, dict):
        if node.get("additionalProperties") is False and "properties" in node:
            found.append(frozenset(node["properties"]))
        for value in node.values():
            closed_key_sets(value, found)
    elif isinstance(node, list):
        for value in node:
            closed_key_sets(value, found)
    return found


def parser_key_sets(source):
    """The key lists of every allow_only({...}) call of the manifest parser."""
    return [frozenset(re.findall(r'"([^"]+)"', body))
            for body in re.findall(r"allow_only\(\{(.*?)\}\)", source, re.S)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--segue", required=True)
    ap.add_argument("--schema", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--catalogue", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--plugin-path", action="append", default=[])
    args = ap.parse_args()
    args.source_dir = os.path.abspath(args.source_dir)

    schema = json.load(open(args.schema))
    jsonschema.Draft7Validator.check_schema(schema)
    validator = jsonschema.Draft7Validator(schema)
    plugin_args = [a for p in args.plugin_path for a in ("--plugin-path", p)]
    failures = []

    def segue_validate(path):
        r = subprocess.run([args.segue, "validate", path, "--quiet"] + plugin_args,
                           capture_output=True, text=True)
        return r.returncode, (r.stderr.strip().splitlines() or [""])[-1]

    def schema_errors(doc):
        return sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))

    # 0. the schema closes the same objects, with the same keys, as the parser's allow_only() lists
    #    (a key added to sdk/src/task/manifest.cpp or to a check type's unit, sdk/src/task/checks/,
    #    but not to the schema fails here)
    task_dir = os.path.join(args.source_dir, "sdk", "src", "task")
    parser_files = [os.path.join(task_dir, "manifest.cpp")] + \
        sorted(glob.glob(os.path.join(task_dir, "checks", "*.cpp")))
    schema_sets = set(closed_key_sets(schema, []))
    n_lists = 0
    for parser_file in parser_files:
        rel = os.path.relpath(parser_file, args.source_dir)
        parser_sets = parser_key_sets(open(parser_file).read())
        n_lists += len(parser_sets)
        for keys in parser_sets:
            if keys not in schema_sets:
                closest = max(schema_sets, key=lambda s: len(s & keys) - len(s ^ keys))
                failures.append(f"{rel} allows {sorted(keys)}, no closed schema object has exactly these "
                                f"keys (closest: missing {sorted(keys - closest)}, extra {sorted(closest - keys)})")
    if n_lists == 0:
        failures.append("no allow_only() call found in sdk/src/task/manifest.cpp and checks/")
    print(f"{n_lists} allow_only() key lists of manifest.cpp and checks/*.cpp found in the schema")

    # 1. every sample task manifest is valid for both
    samples = sorted(glob.glob(os.path.join(args.source_dir, "samples", "**", "*.json"), recursive=True))
    n_valid = 0
    for path in samples:
        doc = json.load(open(path))
        if not is_task_manifest(doc):
            continue
        n_valid += 1
        errors = schema_errors(doc)
        code, message = segue_validate(path)
        rel = os.path.relpath(path, args.source_dir)
        if errors:
            e = errors[0]
            failures.append(f"{rel}: valid for segue, rejected by the schema at /"
                            f"{'/'.join(map(str, e.absolute_path))}: {e.message}")
        if code != 0:
            failures.append(f"{rel}: segue validate exited {code}: {message}")
        print(f"valid    {rel}: schema {'FAIL' if errors else 'ok'}, segue validate exit {code}")
    if n_valid == 0:
        failures.append("no sample task manifest found")

    # 2. every catalogue entry is rejected by both; the unedited base is accepted by both (so each
    #    rejection is caused by its edit)
    catalogue = json.load(open(args.catalogue))
    base_path = os.path.join(args.source_dir, catalogue["base"])
    base = absolutize(json.load(open(base_path)), os.path.dirname(base_path))
    out = os.path.join(args.work, "catalogue")
    os.makedirs(out, exist_ok=True)
    entries = [{"name": "_base"}] + catalogue["entries"]
    for entry in entries:
        doc = apply_edits(base, entry)
        path = os.path.join(out, entry["name"] + ".json")
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)
        errors = schema_errors(doc)
        code, message = segue_validate(path)
        if entry["name"] == "_base":
            if errors or code != 0:
                failures.append(f"catalogue base: expected valid, schema errors {len(errors)}, "
                                f"segue validate exit {code}: {message}")
            continue
        schema_says = errors[0].message if errors else "accepted"
        print(f"invalid  {entry['name']}: schema: {schema_says[:90]} | segue ({code}): {message[:120]}")
        if not errors:
            failures.append(f"{entry['name']}: rejected by segue validate, accepted by the schema")
        if code != 2:
            failures.append(f"{entry['name']}: segue validate exited {code}, expected 2: {message}")

    print(f"{n_valid} sample manifests, {len(entries) - 1} catalogue entries (in {out})")
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
