"""The pick-and-place sample trained and run from Python: the model file and trajectory.csv are
byte for byte the `segue` command's for the same seed; the bad inputs of the CLI's catalogue
(tests/catalogue) raise segue.InputError with the command's message."""
import copy
import json
import os

import pytest

import segue
from conftest import PICK, SOURCE_DIR, sample, segue_cli


def test_train_and_run_are_byte_identical_to_the_cli(tmp_path, teacher_cli_model):
    task = segue.Task.load(sample("teacher_diagonal.json"))
    model = task.train(seed=3)
    model.save(tmp_path / "py.model.json")
    assert (tmp_path / "py.model.json").read_bytes() == teacher_cli_model.read_bytes()

    result = task.run(model)
    result.write(tmp_path / "py_run")
    code, _, err = segue_cli("run", sample("teacher_diagonal.json"), "--model", str(teacher_cli_model),
                             "-o", str(tmp_path / "cli_run"), "--quiet")
    assert code in (0, 1), err  # 1: a check failed (seed 3 is not the sample's seed)
    assert (tmp_path / "py_run" / "trajectory.csv").read_bytes() == \
        (tmp_path / "cli_run" / "trajectory.csv").read_bytes()
    py_metrics = json.loads((tmp_path / "py_run" / "metrics.json").read_text())
    cli_metrics = json.loads((tmp_path / "cli_run" / "metrics.json").read_text())
    assert py_metrics == cli_metrics
    # The CLI's model loaded in Python runs the same trajectory.
    again = task.run(segue.Model.load(teacher_cli_model, task))
    assert (again.q == result.q).all()
    assert result.passed == (code == 0)


CATALOGUE = os.path.join(SOURCE_DIR, "tests", "catalogue")


def catalogue_entries():
    with open(os.path.join(CATALOGUE, "catalogue.json")) as f:
        entries = json.load(f)["entries"]
    # The committed bad files that `segue train` reads: manifests, and CSVs, robots and networks
    # put into the base manifest (as run_catalogue.py does).
    return [e for e in entries
            if "file" in e and "stderr" in e and e["kind"] in ("manifest", "csv", "robot", "network", "model")]


WRAP = {"csv": ("training", "demonstrations"), "robot": ("robot",), "network": ("skills", 0, "config", "network_file")}


def absolute_base():
    base_path = os.path.join(CATALOGUE, "files", "base.json")
    if not os.path.exists(base_path):
        base_path = sample("teacher_diagonal.json")
    with open(base_path) as f:
        base = json.load(f)
    folder = os.path.dirname(base_path)
    fix = lambda p: p if os.path.isabs(p) else os.path.normpath(os.path.join(folder, p))
    base["robot"] = fix(base["robot"])
    for skill in base["skills"]:
        for key, value in list(skill.get("config", {}).items()):
            if key.endswith("_file"):
                skill["config"][key] = fix(value)
    base["training"]["demonstrations"] = [fix(d) for d in base["training"]["demonstrations"]]
    return base


@pytest.mark.parametrize("entry", catalogue_entries(), ids=lambda e: e["name"])
def test_catalogue_bad_input_raises_input_error(entry, tmp_path):
    files = os.path.join(CATALOGUE, "files")
    path = os.path.join(CATALOGUE, entry["file"])
    manifest = path
    if entry["kind"] in WRAP:
        wrapper = copy.deepcopy(absolute_base())
        node = wrapper
        *keys, last = WRAP[entry["kind"]]
        for k in keys:
            node = node[k]
        node[last] = [path] if entry["kind"] == "csv" else path
        manifest = str(tmp_path / "manifest.json")
        with open(manifest, "w") as f:
            json.dump(wrapper, f, indent=1)
    expected = entry["stderr"]
    command = "segue run: error: " if entry["kind"] == "model" else "segue train: error: "
    assert expected.startswith(command)
    expected = expected[len(command):]
    for key, value in [("{file}", path), ("{manifest}", manifest), ("{files}", files),
                       ("{samples}", PICK)]:
        expected = expected.replace(key, value)
    with pytest.raises(segue.InputError) as caught:
        if entry["kind"] == "model":  # `segue run BASE --model FILE`
            base = tmp_path / "base.json"
            base.write_text(json.dumps(absolute_base(), indent=1))
            segue.Model.load(path, segue.Task.load(str(base)))
        else:
            segue.Task.load(manifest).train(seed=0)
    assert str(caught.value) == expected
