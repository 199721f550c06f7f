#!/usr/bin/python3
"""Every fenced code block of the docs is checked, or marked with the reason it is not (label "docs").

The blocks of every Markdown file of the source tree (docs/*.md, README.md, the folder READMEs,
samples/**/README.md, ...) are classified by their info string, their content and an optional
annotation, an HTML comment on the line right before the fence:

  <!-- doc-test: skip REASON -->                 not checked; the reason is required
  <!-- doc-test: manifest cwd=DIR -->            a whole manifest: `segue validate`, its relative
                                                 paths resolved against DIR (a source folder)
  <!-- doc-test: manifest-part base=FILE [at=POINTER] -->
                                                 part of a manifest (`...` elides): its keys must be
                                                 keys the schema has at POINTER (default: the top
                                                 level); without elisions it is also put into FILE
                                                 (at POINTER, or its top-level keys replaced) and the
                                                 result must pass `segue validate`
                                                 (keys-only: the keys alone, for a part that does
                                                 not fit FILE)
  <!-- doc-test: excerpt file=FILE -->           every line of the block is in FILE (whitespace
                                                 aside): a quotation of a sample
  <!-- doc-test: cpp-fragment stubs=FILE -->     C++ statements: compiled against the installed SDK
                                                 inside a function, after the block's #include lines
                                                 and FILE (declarations of what the fragment leaves
                                                 to the reader: read_joints(), ...)
  <!-- doc-test: cmake-project dir=DIR -->       a CMake build description: DIR copied, the block
                                                 as its CMakeLists.txt, configured against the
                                                 installed SDK, built; every plugin built must pass
                                                 every `segue check-plugin` check

Without an annotation:
  ```cpp / ```c with SEGUE_EXPORT_SKILLS or segue_entry: a plugin, built with
      segue_add_skill_plugin() against the SDK installed to a temporary prefix (find_package(segue)),
      and `segue check-plugin` must pass every check (config-example included);
  ```cpp / ```c with `int main`: a program, built against segue::sdk;
  ```sh (or a block whose first word runs segue): every `segue` / `segue-sim` command's
      sub-command and options must be in its `--help`, and every path of the repository or the build
      tree it names must exist;
  ```python: compiles, and every `segue.NAME` it uses exists in the built package;
  ```json that parses as a manifest (skills and quantities): as `manifest` with cwd = the file's folder.
Anything else (an unannotated fragment, a block that yields nothing to check) fails the test.

Inline code outside the blocks: every `segue ...` / `segue-sim ...` span is checked like a command
line, every span that is a path of the repository must exist (from the root or the file's folder),
and every `segue_add_...()` named must be a CMake function of the source tree, and one the installed
package has unless the line says it is the repository's own (or the file is a folder README of
plugins/, tests/ or sdk/).

usage: check_doc_blocks.py --segue SEGUE --source-dir SRC --build-dir BUILD --work DIR
         [--segue-sim SEGUE_SIM] [--only FILE[:LINE]]...
"""
import argparse
import json
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import check_keys  # noqa: E402  (the schema's key table)

FENCE = re.compile(r"^(\s*)(```+)\s*([\w+-]*)\s*(.*)$")
ANNOTATION = re.compile(r"^\s*<!--\s*doc-test:\s*(\S+)\s*(.*?)\s*-->\s*$")
SKIP_DIRS = {".git", "build", "node_modules", "__pycache__"}
# `segue --scan-library LIB`: the plugin scanner's child mode (docs/robustness.md), not in --help.
HIDDEN_OPTIONS = {"--scan-library"}


class Block:
    def __init__(self, path, line, info, text, annotation):
        self.path, self.line, self.info, self.text, self.annotation = path, line, info, text, annotation

    def where(self):
        return f"{self.path}:{self.line}"


def markdown_files(src):
    out = []
    for root, dirs, files in os.walk(src):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith((".", "build")))
        out += [pathlib.Path(root) / f for f in sorted(files) if f.endswith(".md")]
    return out


def blocks_of(src, path):
    lines = path.read_text().split("\n")
    rel = str(path.relative_to(src))
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, info = i, m.group(3)
        body = []
        i += 1
        while i < len(lines) and not re.match(r"^\s*```+\s*$", lines[i]):
            body.append(lines[i])
            i += 1
        annotation = None
        if start > 0:
            a = ANNOTATION.match(lines[start - 1])
            if a:
                annotation = (a.group(1), a.group(2))
        out.append(Block(rel, start + 1, info, "\n".join(body), annotation))
        i += 1
    return out


def options_of(text):
    out = {}
    for token in shlex.split(text):
        k, _, v = token.partition("=")
        out[k] = v
    return out


class Checker:
    def __init__(self, args):
        self.args = args
        self.src = pathlib.Path(args.source_dir).resolve()
        self.build = pathlib.Path(args.build_dir).resolve()
        self.work = pathlib.Path(args.work).resolve()
        self.segue = str(pathlib.Path(args.segue).resolve())
        self.segue_sim = str(pathlib.Path(args.segue_sim).resolve()) if args.segue_sim else ""
        self.prefix = None
        self.helps = {}
        self.schema = check_keys.schema_locations(self.src)
        self.python_names = None
        self.cmake_functions = None
        self.counter = 0

    # ---- shared helpers ----
    def run(self, cmd, cwd=None, timeout=300, env=None):
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
        return p.returncode, p.stdout + p.stderr

    def fresh(self, name):
        self.counter += 1
        d = self.work / f"{self.counter:02d}_{name}"
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
        return d

    def installed_prefix(self):
        if self.prefix is None:
            prefix = self.work / "prefix"
            if self.args.reuse_prefix and (prefix / "bin" / "segue").exists():
                self.prefix = prefix
                return prefix
            shutil.rmtree(prefix, ignore_errors=True)
            code, out = self.run(["cmake", "--install", str(self.build), "--prefix", str(prefix)])
            if code != 0:
                raise RuntimeError("cmake --install failed:\n" + out)
            self.prefix = prefix
        return self.prefix

    def installed_cmake_functions(self):
        if not hasattr(self, "_installed_functions"):
            found = set()
            for cmake in (self.installed_prefix() / "lib" / "cmake" / "segue").glob("*.cmake"):
                found |= set(re.findall(r"^\s*(?:function|macro)\((\w+)", cmake.read_text(), re.M))
            self._installed_functions = found
        return self._installed_functions

    def check_plugin(self, library):
        segue = str(self.installed_prefix() / "bin" / "segue")
        code, out = self.run([segue, "check-plugin", str(library)], timeout=300)
        bad = [l.strip() for l in out.split("\n")
               if re.search(r": (FAILED|WARNING|SKIPPED|CRASHED|TIMEOUT)", l)]
        if code != 0 or bad:
            return [f"segue check-plugin {library.name} (exit {code}): not every check passed: "
                    + "; ".join(bad or out.strip().split("\n")[-3:])]
        return []

    def cmake_build(self, project_dir):
        build = project_dir / "build"
        code, out = self.run(["cmake", "-S", str(project_dir), "-B", str(build),
                              "-DCMAKE_BUILD_TYPE=Release",
                              f"-DCMAKE_PREFIX_PATH={self.installed_prefix()}"])
        if code != 0:
            return None, ["cmake configure failed:\n" + out[-3000:]]
        code, out = self.run(["cmake", "--build", str(build), "-j2"], timeout=600)
        if code != 0:
            return None, ["build failed:\n" + out[-3000:]]
        return build, []

    def validate(self, manifest, cwd):
        code, out = self.run([self.segue, "validate", str(manifest)], cwd=cwd)
        return [] if code == 0 else [f"segue validate (exit {code}): {out.strip()}"]

    def shadow_folder(self, folder, name):
        """A folder whose entries are links to FOLDER's: a manifest written there resolves its
        relative paths as one in FOLDER would, without writing into the source tree."""
        d = self.fresh(name)
        for entry in folder.iterdir():
            (d / entry.name).symlink_to(entry)
        return d

    # ---- block kinds ----
    def check(self, block):
        kind, rest = block.annotation if block.annotation else (None, "")
        if kind == "skip":
            if not rest:
                return "skip", ["`doc-test: skip` needs a reason"]
            return "skip", []
        if kind == "manifest":
            return "manifest", self.manifest(block, options_of(rest))
        if kind == "manifest-part":
            return "manifest-part", self.manifest_part(block, options_of(rest))
        if kind == "excerpt":
            return "excerpt", self.excerpt(block, options_of(rest))
        if kind == "cpp-fragment":
            return "cpp-fragment", self.cpp_fragment(block, options_of(rest))
        if kind == "cmake-project":
            return "cmake-project", self.cmake_project(block, options_of(rest))
        if kind is not None:
            return kind, [f"unknown annotation 'doc-test: {kind}'"]
        info = block.info.lower()
        if info in ("c", "cpp", "c++"):
            if "SEGUE_EXPORT_SKILLS" in block.text or "segue_entry" in block.text:
                return "plugin", self.plugin(block, "c" if info == "c" else "cpp")
            if re.search(r"\bint\s+main\s*\(", block.text):
                return "program", self.program(block, "c" if info == "c" else "cpp")
            return "fragment", ["a C/C++ fragment (no plugin, no main): make it a whole program "
                                "or mark it <!-- doc-test: skip REASON -->"]
        if info == "json":
            try:
                doc = json.loads(block.text)
            except ValueError:
                doc = None
            if isinstance(doc, dict) and "skills" in doc and "quantities" in doc:
                return "manifest", self.manifest(block, {"cwd": str(pathlib.Path(block.path).parent)})
            return "json", ["JSON that is no whole manifest: annotate it (manifest-part, or skip "
                            "with a reason)"]
        if info == "python":
            return "python", self.python(block)
        first = block.text.strip().split()[0] if block.text.strip() else ""
        if info in ("sh", "bash", "shell", "console") or self.is_segue(first):
            return "sh", self.shell(block)
        return "unclassified", [f"a block with info string '{block.info}' is neither checked nor "
                                "marked: add <!-- doc-test: skip REASON --> or another annotation"]

    def manifest(self, block, opts):
        if "cwd" not in opts:
            return ["`doc-test: manifest` needs cwd=DIR"]
        folder = self.src / opts["cwd"]
        if not folder.is_dir():
            return [f"cwd={opts['cwd']}: no such folder"]
        d = self.shadow_folder(folder, "manifest")
        path = d / "doc_block.json"
        path.write_text(block.text)
        return self.validate(path, d)

    @staticmethod
    def without_elisions(text):
        t = re.sub(r"\[\s*\.\.\.\s*\]", "[]", text)
        t = re.sub(r"\{\s*\.\.\.\s*\}", "{}", t)
        t = re.sub(r",\s*\.\.\.", "", t)
        t = re.sub(r"\.\.\.\s*,?", "", t)
        return t, t != text

    def keys_against_schema(self, value, location, problems):
        table = self.schema

        def variants(loc):
            return [l for l in table if l.startswith(loc + "[") and "/" not in l[len(loc):]]

        if isinstance(value, list):
            for item in value:
                self.keys_against_schema(item, location + "/*", problems)
            return
        if not isinstance(value, dict):
            return
        known = None
        if location in table or variants(location):
            kind = value.get("type")
            if isinstance(kind, str) and f"{location}[{kind}]" in table:
                location = f"{location}[{kind}]"
                known = table[location]
            else:
                known = set(table.get(location, set()))
                for v in variants(location):
                    known |= table[v]
        elif location + "/*" in table or any(l.startswith(location + "/*") for l in table):
            for item in value.values():
                self.keys_against_schema(item, location + "/*", problems)
            return
        if known is None or "*" in known:
            return  # free-form (a skill's config, variables, frames, a map of quantities)
        base = location.rstrip("/")
        for key, sub in value.items():
            if key not in known:
                problems.append(f"key '{key}' at {location} is not in docs/manifest.schema.json "
                                f"(known: {', '.join(sorted(known))})")
                continue
            self.keys_against_schema(sub, f"{base}/{key}" if base else f"/{key}", problems)

    def manifest_part(self, block, opts):
        if "base" not in opts:
            return ["`doc-test: manifest-part` needs base=FILE"]
        base_file = self.src / opts["base"]
        if not base_file.is_file():
            return [f"base={opts['base']}: no such file"]
        at = opts.get("at", "")
        text, elided = self.without_elisions(block.text)
        stripped = text.strip()
        if not stripped.startswith(("{", "[")) or (stripped.startswith("{") and at == "" and
                                                  not stripped.startswith('{"')):
            stripped = "{" + stripped + "}"
        try:
            part = json.loads(stripped)
        except ValueError as e:
            return [f"not JSON once its elisions are removed: {e}"]
        problems = []
        location = re.sub(r"/\d+", "/*", at) if at else "/"
        self.keys_against_schema(part, location, problems)
        if problems or elided or "keys-only" in opts:
            return problems
        manifest = json.loads(base_file.read_text())
        if at:
            parent, key = manifest, None
            parts = [p for p in at.split("/") if p]
            for p in parts[:-1]:
                parent = parent[int(p)] if isinstance(parent, list) else parent[p]
            key = parts[-1]
            if isinstance(parent, list):
                parent[int(key)] = part
            else:
                parent[key] = part
        else:
            if not isinstance(part, dict):
                return ["a top-level part must be an object of manifest keys"]
            manifest.update(part)
        d = self.shadow_folder(base_file.parent, "part")
        path = d / "doc_block.json"
        path.write_text(json.dumps(manifest, indent=1))
        return self.validate(path, d)

    def excerpt(self, block, opts):
        if "file" not in opts or not (self.src / opts["file"]).is_file():
            return ["`doc-test: excerpt` needs file=FILE, a file of the source tree"]
        text = " ".join((self.src / opts["file"]).read_text().split())
        return [f"line '{line.strip()}' is not in {opts['file']}" for line in block.text.split("\n")
                if line.strip() and " ".join(line.split()) not in text]

    def plugin(self, block, language):
        d = self.fresh("plugin")
        source = d / f"doc_plugin.{language}"
        source.write_text(block.text + "\n")
        links = ""
        if "segue/plugin/config.hpp" in block.text:
            links = ("find_package(nlohmann_json REQUIRED)\n"
                     "target_link_libraries(doc_plugin PRIVATE nlohmann_json::nlohmann_json)\n")
        (d / "CMakeLists.txt").write_text(
            "cmake_minimum_required(VERSION 3.22)\nproject(doc_plugin LANGUAGES C CXX)\n"
            "find_package(segue CONFIG REQUIRED)\n"
            f"segue_add_skill_plugin(doc_plugin {source.name})\n{links}"
            "target_compile_options(doc_plugin PRIVATE -Wall -Wextra -Werror)\n")
        build, problems = self.cmake_build(d)
        if problems:
            return problems
        return self.check_plugin(build / "libdoc_plugin.so")

    def program(self, block, language):
        d = self.fresh("program")
        source = d / f"doc_program.{language}"
        source.write_text(block.text + "\n")
        (d / "CMakeLists.txt").write_text(
            "cmake_minimum_required(VERSION 3.22)\nproject(doc_program LANGUAGES C CXX)\n"
            "find_package(segue CONFIG REQUIRED)\n"
            f"add_executable(doc_program {source.name})\n"
            "target_link_libraries(doc_program PRIVATE segue::sdk)\n"
            "target_compile_features(doc_program PRIVATE cxx_std_20)\n")
        _, problems = self.cmake_build(d)
        return problems

    def cpp_fragment(self, block, opts):
        stubs = self.src / opts.get("stubs", "")
        if "stubs" not in opts or not stubs.is_file():
            return ["`doc-test: cpp-fragment` needs stubs=FILE, a file of the source tree"]
        lines = block.text.split("\n")
        includes = [l for l in lines if l.startswith("#include")]
        body = [l for l in lines if not l.startswith("#include")]
        d = self.fresh("fragment")
        (d / "doc_fragment.cpp").write_text(
            "\n".join(includes) + f'\n#include "{stubs}"\n\nvoid doc_fragment() {{\n'
            + "\n".join(body) + "\n}\n")
        (d / "CMakeLists.txt").write_text(
            "cmake_minimum_required(VERSION 3.22)\nproject(doc_fragment LANGUAGES CXX)\n"
            "find_package(segue CONFIG REQUIRED)\n"
            "add_library(doc_fragment OBJECT doc_fragment.cpp)\n"
            "target_link_libraries(doc_fragment PRIVATE segue::sdk)\n"
            "target_compile_features(doc_fragment PRIVATE cxx_std_20)\n"
            "target_compile_options(doc_fragment PRIVATE -Wall -Wextra -Werror -Wno-unused)\n")
        _, problems = self.cmake_build(d)
        return problems

    def cmake_project(self, block, opts):
        if "dir" not in opts:
            return ["`doc-test: cmake-project` needs dir=DIR"]
        d = self.fresh("cmake")
        project = d / "project"
        shutil.copytree(self.src / opts["dir"], project)
        (project / "CMakeLists.txt").write_text(
            "cmake_minimum_required(VERSION 3.22)\nproject(doc_cmake LANGUAGES C CXX)\n"
            + block.text + "\n")
        build, problems = self.cmake_build(project)
        if problems:
            return problems
        libraries = sorted(build.glob("*.so"))
        if not libraries:
            return ["the project built no plugin"]
        for library in libraries:
            problems += self.check_plugin(library)
        return problems

    def python(self, block):
        try:
            compile(block.text, block.where(), "exec")
        except SyntaxError as e:
            return [f"not valid Python: {e}"]
        names = sorted(set(re.findall(r"\bsegue\.(\w+)", block.text)))
        if not names:
            return []
        if self.python_names is None:
            package = self.build / "python"
            if not (package / "segue").exists():
                self.python_names = set()
            else:
                env = dict(os.environ, PYTHONPATH=str(package))
                code, out = self.run(["/usr/bin/python3", "-c",
                                      "import segue; print('\\n'.join(dir(segue)))"], env=env)
                self.python_names = set(out.split()) if code == 0 else set()
        if not self.python_names:
            return []  # the build has no Python package (SEGUE_BUILD_PYTHON=OFF)
        return [f"segue.{n} is not in the Python package" for n in names
                if n not in self.python_names]

    # ---- shell ----
    @staticmethod
    def is_segue(word):
        return os.path.basename(word) in ("segue", "segue-sim")

    def help_of(self, program, command):
        key = (program, command)
        if key not in self.helps:
            binary = self.segue if program == "segue" else self.segue_sim
            if not binary:
                self.helps[key] = None
            else:
                cmd = [binary] + ([command] if command else []) + ["--help"]
                code, out = self.run(cmd)
                self.helps[key] = out if code == 0 else ""
        return self.helps[key]

    def shell(self, block):
        lines, current = [], ""
        for raw in block.text.split("\n"):
            line = raw.rstrip()
            if line.endswith("\\"):
                current += line[:-1] + " "
                continue
            lines.append(current + line)
            current = ""
        problems, checked = [], 0
        for line in lines:
            line = re.sub(r"(^|\s)#.*$", "", line).strip()
            if not line:
                continue
            for command in re.split(r"&&|\|\||;|\|", line):
                words = command.split()
                if not words:
                    continue
                while words and re.fullmatch(r"\w+=\S*", words[0]):  # VAR=value prefixes
                    checked += self.path_exists(words[0].split("=", 1)[1], problems)
                    words = words[1:]
                if not words:
                    continue
                if words[0] in ("export", "cd"):
                    continue
                if self.is_segue(words[0]):
                    checked += 1
                    problems += self.segue_command(words)
                for w in words[1:]:
                    checked += self.path_exists(w, problems)
                checked += self.path_exists(words[0], problems)
        if checked == 0:
            problems.append("nothing in this block can be checked (no segue command, no path of "
                            "the repository): mark it <!-- doc-test: skip REASON -->")
        return problems

    def path_exists(self, word, problems):
        word = word.strip("'\"`()")
        if re.search(r"[*$<>\[\]]|\.\.\.|[A-Z]{3,}", word) or "=" in word:
            return 0
        top = word.split("/")[0]
        if "/" not in word or top in ("", "~", "."):
            return 0  # absolute, home or relative to a folder the block changed to
        if top == "build":
            # build/X/...: a path of the build tree when X is one of its folders (a project's own
            # build folder, as in `check-plugin build/libmy_skill.so`, is not the SDK's)
            if not (self.build / word.split("/")[1]).is_dir():
                return 0
            path = self.build / "/".join(word.split("/")[1:])
            if not path.exists():
                problems.append(f"'{word}' does not exist in the build tree ({path})")
            return 1
        if (self.src / top).is_dir() and top not in ("out",) and not (self.src / top).is_symlink():
            if not (self.src / word).exists():
                problems.append(f"'{word}' does not exist in the source tree")
            return 1
        return 0

    def segue_command(self, words):
        program = os.path.basename(words[0])
        args = words[1:]
        if program == "segue":
            if args and args[0].endswith(":"):
                return []  # a message ("segue train: warning: ..."), not a command line
            if not args or args[0].startswith("-"):
                command = None
            else:
                command, args = args[0], args[1:]
        else:
            command = None
        help_text = self.help_of(program, command)
        if help_text is None:
            return []  # segue-sim not built
        if help_text == "":
            return [f"'{program} {command}': not a command ({program} {command} --help fails)"]
        problems = []
        options = [o for a in args for o in a.strip("[]()'\",;").split("/")]
        for a in options:
            a = a.strip("[]()'\",;")
            if not a.startswith("--") or a in ("--help", "--verbose", "--allow-unsafe-plugins"):
                continue
            option = a.split("=")[0]
            if program == "segue" and command is None and option in HIDDEN_OPTIONS:
                continue
            if not re.search(r"(^|[\s\[(,|])" + re.escape(option) + r"\b(?!-)", help_text):
                problems.append(f"'{program} {command or ''}': option {option} is not in its --help")
        return problems


def prose_checks(checker, path):
    """Inline code outside the blocks: `segue ...` command lines against their --help, paths of the
    repository (from the root or the file's folder), and the CMake functions the docs name."""
    src = checker.src
    # the blocks blanked out, their lines kept (the line numbers of the messages are the file's)
    text = re.sub(r"```.*?```", lambda m: "\n" * m.group(0).count("\n"), path.read_text(),
                  flags=re.S)
    tops = {p.name for p in src.iterdir() if p.is_dir() and not p.name.startswith((".", "build"))}
    if checker.cmake_functions is None:
        checker.cmake_functions = set()
        for cmake in list(src.glob("**/CMakeLists.txt")) + list(src.glob("**/*.cmake")):
            if not any(part.startswith(("build", ".")) for part in cmake.relative_to(src).parts):
                checker.cmake_functions |= set(re.findall(r"^\s*(?:function|macro)\((\w+)",
                                                          cmake.read_text(), re.M))
    problems, count = [], 0
    lines_of_text = text.split("\n")
    for m in re.finditer(r"`([^`\n]+)`", text):
        span = m.group(1)
        words = span.split()
        if not words:
            continue
        line = text.count("\n", 0, m.start()) + 1
        if words[0] in ("segue", "segue-sim"):
            count += 1
            problems += [f"`{span}`: {p}" for p in checker.segue_command(words)]
        word = words[0].rstrip(".,;:)")
        if "/" in word and word.split("/")[0] in tops and \
                not re.search(r"[*<>$\[\]{}]|\.\.\.|[A-Z]{3,}", word):
            count += 1
            if not (src / word).exists() and not (path.parent / word).exists():
                problems.append(f"`{span}`: no such file or folder in the source tree")
        for name in re.findall(r"\b(segue_add_\w+)\(\)", span):
            count += 1
            if name not in checker.cmake_functions:
                problems.append(f"`{span}`: no CMake function {name} in the source tree")
            elif name not in checker.installed_cmake_functions() and not re.search(
                    r"repositor|in-tree|source tree", lines_of_text[line - 1]) and \
                    not str(path.relative_to(src)).startswith(("plugins/", "tests/", "sdk/")):
                problems.append(f"`{span}` (line {line}): {name} is not in the installed package "
                                "(lib/cmake/segue); say it is the repository's own, or name "
                                "segue_add_skill_plugin()")
    return count, problems


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--segue", required=True)
    parser.add_argument("--segue-sim", default="")
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--only", action="append", default=[])
    parser.add_argument("--reuse-prefix", action="store_true",
                        help="keep WORK/prefix from an earlier run (while editing docs)")
    args = parser.parse_args()
    checker = Checker(args)
    checker.work.mkdir(parents=True, exist_ok=True)
    for variable in ("SEGUE_PLUGIN_PATH", "SEGUE_CHECK_CHILD", "SEGUE_ALLOC_COUNTER"):
        os.environ.pop(variable, None)
    failures, counts = 0, {}
    started = time.monotonic()
    for path in markdown_files(checker.src):
        for block in blocks_of(checker.src, path):
            if args.only and not any(block.where() == o or block.path == o for o in args.only):
                continue
            t0 = time.monotonic()
            try:
                kind, problems = checker.check(block)
            except Exception as e:  # noqa: BLE001  (a broken check is a failure of the block)
                kind, problems = "error", [f"{type(e).__name__}: {e}"]
            counts[kind] = counts.get(kind, 0) + 1
            status = "FAIL" if problems else ("skip" if kind == "skip" else "ok")
            print(f"{status:4} {block.where():38} {kind:14} {time.monotonic() - t0:5.1f} s")
            for p in problems:
                print("       " + p.replace("\n", "\n       "))
            failures += 1 if problems else 0
    prose, prose_failed = 0, 0
    for path in markdown_files(checker.src):
        if args.only and not any(str(path.relative_to(checker.src)) == o.split(":")[0]
                                 for o in args.only):
            continue
        count, problems = prose_checks(checker, path)
        prose += count
        if problems:
            prose_failed += 1
            print(f"FAIL {str(path.relative_to(checker.src)):38} inline code")
            for p in problems:
                print("       " + p)
    print(f"inline code: {prose} command lines, paths and CMake functions checked")
    failures += prose_failed
    summary = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    print(f"\n{sum(counts.values())} blocks ({summary}); {failures} failed; "
          f"{time.monotonic() - started:.0f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
