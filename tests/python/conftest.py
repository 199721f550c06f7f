"""Shared by the Python package's tests (tests/python/README.md): where the sources, the build's
`segue` command and a scratch folder are. ctest sets SEGUE_SOURCE_DIR and SEGUE_CLI and runs these
with PYTHONPATH=<build>/python."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("SEGUE_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("SEGUE_CLI", os.path.join(SOURCE_DIR, "build", "hosts", "segue", "segue"))
PICK = os.path.join(SOURCE_DIR, "samples", "pick_and_place")


def sample(name):
    return os.path.join(PICK, name)


def segue_cli(*argv):
    """The `segue` command (the bundled plugins only); returns (exit code, stdout, stderr)."""
    env = dict(os.environ)
    env.pop("SEGUE_PLUGIN_PATH", None)
    proc = subprocess.run([CLI, *argv], capture_output=True, text=True, env=env, timeout=600)
    return proc.returncode, proc.stdout, proc.stderr


@pytest.fixture(scope="session")
def teacher_cli_model(tmp_path_factory):
    """teacher_diagonal trained by the CLI, seed 3 (not the manifest's 0: --seed is honoured)."""
    path = tmp_path_factory.mktemp("cli") / "teacher.model.json"
    code, _, err = segue_cli("train", sample("teacher_diagonal.json"), "-o", str(path), "--seed", "3", "--quiet")
    assert code == 0, err
    return path
