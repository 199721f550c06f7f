#!/usr/bin/python3
"""The keys a manifest may hold, three ways: the code, the schema and the docs (ctest label "docs").

1. The code: every `allow_only({...})` of the manifest readers (sdk/src/task/, its checks and the
   simulation section) and every `expect_object(j, pointer, {...})` of the robot reader
   (sdk/src/robot/description.cpp), read from the sources. Each call site is named
   FILE:FUNCTION#N (the Nth site in that function) or FILE:FUNCTION[TYPE] (a site under
   `type == "TYPE"`), and SITES below says which manifest location it reads. A call site missing from
   SITES fails the test, so a new reader cannot go unchecked.
2. The schema: docs/manifest.schema.json, walked from its root ($ref, items, additionalProperties,
   per-type branches `if: {type: const}`) to the same locations.
3. The docs: every table of a `docs/*.md` after an annotation `<!-- doc-keys: LOCATION -->` lists the
   keys of LOCATION in its first column (backticked names, several per cell allowed); a cell of the row
   of key K holding `{a, b?, ...}` (names, optionally quoted) lists the keys of LOCATION/K (or
   LOCATION/K/* for an array). `<!-- doc-keys: LOCATION per-type common=a,b -->`: the first column is a
   `type`, the second its keys (the common ones added), each row documenting LOCATION[TYPE].

The same for metrics.json: the keys sdk/src/task/run_output.cpp writes and the values of `mode`
against the list in docs/manifest.md.

Every location two of these know is compared; any key one has and another lacks fails the test with
a line naming the key, the location and where it is missing.
usage: check_keys.py SOURCE_DIR
"""
import json
import pathlib
import re
import sys

# Call site -> the manifest location it reads. "*": any element of an array or any name of a map;
# "[T]": the variant of an object whose "type" (or kind) is T.
SITES = {
    "task/manifest.cpp:parse_document#1": "/",
    "task/manifest.cpp:parse_quantity#1": "/quantities/*",
    "task/manifest.cpp:parse_quantity#2": "/quantities/*/robot",
    "task/manifest.cpp:parse_bounds#1": "/quantities/*/bounds",
    "task/manifest.cpp:parse_skill#1": "/skills/*",
    "task/manifest.cpp:parse_weights#1": "/weights",
    "task/manifest.cpp:parse_demonstration#1": "/training/demonstrations/*",
    "task/manifest.cpp:parse_training#1": "/training",
    "task/manifest.cpp:parse_execution#1": "/execution",
    "task/manifest.cpp:parse_execution#2": "/execution/manual",
    "task/simulation.cpp:parse_simulation#1": "/simulation",
    "task/simulation.cpp:parse_simulation#2": "/simulation/perturbations/*",
    "task/simulation.cpp:parse_robot_options#1": "/simulation/robot",
    "task/simulation.cpp:parse_body#1": "/simulation/bodies/*",
    "task/simulation.cpp:parse_tool#1": "/simulation/robot/tools/*",
    "task/simulation.cpp:parse_render#1": "/simulation/render",
    "task/simulation.cpp:parse_render#2": "/simulation/render/camera",
    "robot/description.cpp:parse_robot#1": "/robot[planar]",
    "robot/description.cpp:entry#1": "/robot[planar]/joints/*[chain]",
    "robot/description.cpp:entry#2": "/robot[planar]/joints/*[joint]",
    "robot/description.cpp:parse_urdf#1": "/robot[urdf]",
    "robot/description.cpp:parse_urdf#2": "/robot[urdf]/chains/*",
    "robot/description.cpp:parse_urdf#3": "/robot[urdf]/extra_joints/*",
    "robot/description.cpp:parse_binding#1": "/quantities/*/robot",
}
# Readers outside the manifest: model files and checkpoints (docs/learning.md describes their
# format in prose); listed so that an unmapped site is an error, not an oversight.
NOT_MANIFEST = {
    "task/model_file.cpp:",
    "task/checkpoint.cpp:",
}
SIM_CHECK_SITE = "task/simulation.cpp:parse_sim_check"

FUNCTION = re.compile(r"^(?: {0,3}(?:[\w:<>&*,]+[ \t]+)+[*&]?|)(~?\w+)\([^;]*$")
NOT_FUNCTIONS = {"if", "for", "while", "switch", "return", "catch", "else"}
CALL = re.compile(r"(?:(\w+)\s*(?:\.|->)\s*allow_only\s*\(\s*\{(.*?)\}\s*\)"
                  r"|\bexpect_object\s*\(\s*[^,()]+(?:\[[^\]]*\])?\s*,\s*[^,]+,\s*\{(.*?)\}\s*\))",
                  re.S)
TYPE_TEST = re.compile(r'==\s*"(\w+)"')


def code_sites(src):
    """{site name: (keys, file:line)} of every allow_only / expect_object call."""
    sites = {}
    files = sorted(src.glob("sdk/src/task/**/*.cpp")) + [src / "sdk/src/robot/description.cpp"]
    for path in files:
        text = path.read_text()
        lines = text.split("\n")
        rel = str(path.relative_to(src / "sdk/src"))
        per_function = {}
        for m in CALL.finditer(text):
            keys = re.findall(r'"([^"]*)"', m.group(2) if m.group(2) is not None else m.group(3))
            if m.group(3) is not None and "initializer_list" in text[m.start() - 200:m.start()]:
                continue  # the definition of expect_object itself
            line_no = text.count("\n", 0, m.start())
            function, start = "?", 0
            for i in range(line_no - 1, -1, -1):
                f = FUNCTION.match(lines[i])
                if f and f.group(1) not in NOT_FUNCTIONS and not lines[i].rstrip().endswith(";"):
                    function, start = f.group(1), i
                    break
            if not keys:
                continue
            n = per_function.get(function, 0) + 1
            per_function[function] = n
            name = f"{rel}:{function}#{n}"
            tested = [t for i in range(start, line_no + 1) for t in TYPE_TEST.findall(lines[i])]
            if f"{rel}:{function}" == SIM_CHECK_SITE and tested:
                name = f"{rel}:{function}[{tested[-1]}]"
            sites[name] = (keys, f"sdk/src/{rel}:{line_no + 1}")
    return sites


def code_locations(src, errors):
    out = {}
    sites = code_sites(src)
    check_types = []
    for name, (keys, where) in sites.items():
        rel = name.split(":")[0]
        if rel.startswith("task/checks/"):
            check_type = pathlib.Path(rel).stem
            function = name.split(":")[1]
            location = f"/checks/*[{check_type}]"
            if function.startswith("parse_") and name.endswith("#2"):
                location += "/near" if check_type == "grasp_window" else "/?"
            elif not name.endswith("#1"):
                location += "/?"
            if location.endswith("/?"):
                errors.append(f"{where}: allow_only of {name} is not mapped to a manifest location "
                              "(tests/docs/check_keys.py, code_locations)")
                continue
            check_types.append(check_type)
        elif name.startswith(SIM_CHECK_SITE + "["):
            location = "/simulation/checks/*[" + name.split("[")[1]
        elif name in SITES:
            location = SITES[name]
        elif any(name.startswith(prefix) for prefix in NOT_MANIFEST):
            continue
        else:
            errors.append(f"{where}: the key list of {name} is not mapped to a manifest location "
                          "(add it to SITES in tests/docs/check_keys.py)")
            continue
        out.setdefault(location, set()).update(keys)
    for name in SITES:
        if name not in sites:
            errors.append(f"tests/docs/check_keys.py: SITES names {name}, which is not in the "
                          "sources any more")
    return out


def schema_locations(src):
    schema = json.loads((src / "docs/manifest.schema.json").read_text())
    out = {}
    refused = {}  # {"not": {"required": [k]}} (or an anyOf of them) in a branch: k is not accepted

    def resolve(node):
        while isinstance(node, dict) and "$ref" in node:
            path = node["$ref"].lstrip("#/").split("/")
            target = schema
            for part in path:
                target = target[part]
            node = target
        return node

    def walk(node, location, depth=0, alternative=False):
        node = resolve(node)
        if not isinstance(node, dict) or depth > 12:
            return
        for one in node.get("anyOf", []) + node.get("oneOf", []):
            walk(one, location, depth + 1, alternative=True)
        negated = node.get("not", {}) if not alternative else {}
        for part in [negated] + negated.get("anyOf", []):
            if set(part) == {"required"}:  # a key the branch refuses (not one of several forms)
                refused.setdefault(location, set()).update(part["required"])
        if "properties" in node:
            out.setdefault(location, set()).update(node["properties"].keys())
            for key, sub in node["properties"].items():
                if sub is not True:
                    walk(sub, f"{location}/{key}" if location != "/" else f"/{key}", depth + 1)
        if "items" in node:
            walk(node["items"], location + "/*", depth + 1)
        if isinstance(node.get("additionalProperties"), dict):
            walk(node["additionalProperties"], location + "/*", depth + 1)
            if "properties" in node:
                out[location].add("*")  # named keys and any other: {"phase": ..., QUANTITY: ...}
        branches = list(node.get("allOf", []))
        if "if" in node:
            branches.append({"if": node["if"], "then": node.get("then"), "else": node.get("else")})
        for branch in branches:
            test = resolve(branch.get("if", {}))
            kind = test.get("properties", {}).get("type", {})
            names = [kind["const"]] if "const" in kind else list(kind.get("enum", []))
            if not names and not test.get("properties") and test.get("required"):
                names = test["required"][:1]  # {"if": {"required": ["chain"]}}: a chain entry
            if not names:
                walk(branch.get("then") or {}, location, depth + 1)  # narrows the base's keys
                continue
            for variant in names:
                if branch.get("then"):
                    walk(branch["then"], f"{location}[{variant}]", depth + 1)
            if branch.get("else"):
                walk(branch["else"], f"{location}[else]", depth + 1)
    walk(schema, "/")
    for location, keys in refused.items():
        if location in out:
            out[location] -= keys
    # The robot's "else" is the planar robot; a planar joint entry is a chain or a joint.
    renames = {"/robot[else]": "/robot[planar]", "/robot[planar]/joints/*[else]":
               "/robot[planar]/joints/*[joint]"}
    fixed = {}
    for location, keys in out.items():
        for old, new in renames.items():
            if location.startswith(old):
                location = new + location[len(old):]
        fixed.setdefault(location, set()).update(keys)
    return fixed


ANNOTATION = re.compile(r"^\s*<!--\s*doc-keys:\s*(\S+)((?:\s+[\w=,-]+)*)\s*-->\s*$")


def cells(row):
    row = row.strip()
    parts = re.split(r"(?<!\\)\|", row.strip("|"))
    return [p.strip() for p in parts]


def backticked_names(cell):
    return [n for n in re.findall(r"`([^`]+)`", cell) if re.fullmatch(r"[a-z_][a-z0-9_]*", n)]


def inline_keys(cell):
    """{a, b?, "c"?} lists in a cell: the keys of a nested object."""
    for group in re.findall(r"\{([^{}]*)\}", cell):
        names = [n.strip().strip('`"?').strip('"') for n in group.split(",")]
        if names and all(re.fullmatch(r"[a-z_][a-z0-9_]*", n) for n in names):
            return names
    return []


def doc_locations(src, errors):
    out = {}  # location -> {key: "file:line"}
    for path in sorted((src / "docs").glob("*.md")):
        lines = path.read_text().split("\n")
        rel = str(path.relative_to(src))
        for i, line in enumerate(lines):
            m = ANNOTATION.search(line)
            if not m:
                continue
            location, options = m.group(1), m.group(2).split()
            per_type = "per-type" in options
            common = []
            for o in options:
                if o.startswith("common="):
                    common = o[len("common="):].split(",")
            j = i + 1
            while j < len(lines) and not lines[j].startswith("|"):
                j += 1
            if j >= len(lines) or j > i + 3:
                errors.append(f"{rel}:{i + 1}: doc-keys annotation without a table after it")
                continue
            j += 2  # header and rule
            rows = 0
            while j < len(lines) and lines[j].startswith("|"):
                row = cells(lines[j])
                where = f"{rel}:{j + 1}"
                if per_type:
                    types = backticked_names(row[0])
                    for t in types:
                        keys = out.setdefault(f"{location}[{t}]", {})
                        for k in common:
                            keys.setdefault(k, where)
                        text = re.sub(r"\{[^{}]*\}|\([^()]*\)", "", row[1])
                        for k in backticked_names(text):
                            keys.setdefault(k, where)
                        for nested in re.finditer(r"`(\w+): \{([^{}]*)\}`", row[1]):
                            keys.setdefault(nested.group(1), where)
                            sub_keys = inline_keys("{" + nested.group(2) + "}")
                            if sub_keys:  # not a map such as {skill: column}
                                sub = out.setdefault(f"{location}[{t}]/{nested.group(1)}", {})
                                for k in sub_keys:
                                    sub.setdefault(k, where)
                else:
                    names = backticked_names(row[0])
                    keys = out.setdefault(location, {})
                    for k in names:
                        keys.setdefault(k, where)
                    for cell in row[1:]:
                        nested = inline_keys(cell) or re.findall(r'`\{"(\w+)":', cell)
                        if nested and len(names) == 1:
                            base = location.rstrip("/") + "/" + names[0]
                            sub = out.setdefault(base + "/{*}", {})
                            for k in nested:
                                sub.setdefault(k, where)
                            break
                rows += 1
                j += 1
            if rows == 0:
                errors.append(f"{rel}:{i + 1}: doc-keys annotation before an empty table")
    return out


def top_level_names(text):
    """The backticked names of TEXT outside any {...} or [...] (a documented key list)."""
    depth, flat = 0, []
    for ch in text:
        depth += ch in "{["
        depth -= ch in "}]"
        flat.append(ch if depth == 0 or ch in "}]" else " ")
    return backticked_names("".join(flat))


def metrics_keys(src, errors):
    """metrics.json, as sdk/src/task/run_output.cpp writes it and docs/manifest.md lists it: its
    top-level keys and the values of `mode` (assigned anywhere in sdk/ and hosts/)."""
    code_text = (src / "sdk/src/task/run_output.cpp").read_text()
    body = code_text[code_text.index("metrics_json("):]
    body = body[:body.index("\n}\n")]
    code = set(re.findall(r'\bj\["(\w+)"\]', body))
    modes = set()
    for path in list(src.glob("sdk/**/*.[ch]pp")) + list(src.glob("hosts/**/*.cpp")):
        modes |= set(re.findall(r'\bmode\s*=\s*"(\w+)"', path.read_text()))
    md = (src / "docs/manifest.md").read_text()
    at = md.find("`DIR/metrics.json`")
    if at < 0:
        errors.append("docs/manifest.md: no `DIR/metrics.json` key list")
        return
    start = md.index("(", at)
    depth, end = 0, start
    for end in range(start, len(md)):
        depth += md[end] == "("
        depth -= md[end] == ")"
        if depth == 0:
            break
    listed = md[start + 1:end]
    line = md.count("\n", 0, start) + 1
    documented = set(top_level_names(listed))
    for key in sorted(code - documented):
        errors.append(f"metrics.json: key '{key}' is written by sdk/src/task/run_output.cpp but not "
                      f"listed in docs/manifest.md:{line}")
    for key in sorted(documented - code):
        errors.append(f"metrics.json: key '{key}' is listed in docs/manifest.md:{line} but not "
                      "written by sdk/src/task/run_output.cpp")
    m = re.search(r"`mode` \{([^}]*)\}", listed)
    documented_modes = {v.strip() for v in m.group(1).split(",")} if m else set()
    for mode in sorted(modes ^ documented_modes):
        side = "set in the code" if mode in modes else "documented"
        errors.append(f"metrics.json: mode '{mode}' is {side} but not "
                      f"{'documented in docs/manifest.md:' + str(line) if mode in modes else 'set by the code'}")


def main():
    src = pathlib.Path(sys.argv[1]).resolve()
    errors = []
    code = code_locations(src, errors)
    schema = schema_locations(src)
    docs_raw = doc_locations(src, errors)
    # A nested list of the docs ("/x/{*}") documents /x or /x/*, whichever the code reads.
    docs = {}
    for location, keys in docs_raw.items():
        if location.endswith("/{*}"):
            base = location[:-4]
            location = base + "/*" if base + "/*" in code else base
        docs.setdefault(location, {}).update(keys)

    def variants(table, location):
        return {l for l in table if l.startswith(location + "[") and "/" not in l[len(location):]}

    def keys_at(table, location, other):
        """The keys `table` gives `location`, as `other` sees that location."""
        if location in table and not (variants(table, location) and variants(other, location)):
            mine = set(table[location])
            if not variants(other, location):
                for v in variants(table, location):  # the other has no variants: the union
                    mine |= set(table[v])
            return mine
        return None

    for location in [l for l, keys in schema.items() if "*" in keys]:
        del schema[location]  # an open map (quantity -> columns): no key list to compare
    sources = [("the code", code), ("docs/manifest.schema.json", schema), ("the docs", docs)]
    compared = 0
    for a in range(len(sources)):
        for b in range(a + 1, len(sources)):
            (name_a, ta), (name_b, tb) = sources[a], sources[b]
            for location in sorted(set(ta) | set(tb)):
                if "[" in location and location.split("[")[0] in ta and location.split("[")[0] in tb \
                        and not (location in ta and location in tb):
                    continue  # a variant only one side splits: compared through the union
                ka, kb = keys_at(ta, location, tb), keys_at(tb, location, ta)
                if ka is None or kb is None:
                    continue
                compared += 1
                for key in sorted(ka - kb):
                    where = f" ({ta[location][key]})" if isinstance(ta.get(location), dict) \
                        and key in ta[location] else ""
                    errors.append(f"{location}: key '{key}' is in {name_a}{where} but not in {name_b}")
                for key in sorted(kb - ka):
                    where = f" ({tb[location][key]})" if isinstance(tb.get(location), dict) \
                        and key in tb[location] else ""
                    errors.append(f"{location}: key '{key}' is in {name_b}{where} but not in {name_a}")
    # Every location the code reads is documented, in the schema and in the docs.
    for location in sorted(code):
        base = location.split("[")[0] if location.endswith("]") else location
        for name, table in sources[1:]:
            if location not in table and base not in table:
                if name == "the docs" and location.startswith("/robot"):
                    continue  # docs/execution.md describes robots in prose, checked via the schema
                if name == "the docs" and location.startswith(("/simulation/bodies", "/simulation/checks",
                                                               "/simulation/robot/tools",
                                                               "/simulation/perturbations")):
                    continue  # docs/simulation.md describes them in prose, checked via the schema
                errors.append(f"{location}: read by the code, but no key list for it in {name}")
    metrics_keys(src, errors)
    print(f"check_keys: {len(code)} code locations, {len(schema)} schema locations, "
          f"{len(docs)} documented locations; {compared} comparisons")
    for e in errors:
        print("FAIL: " + e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
