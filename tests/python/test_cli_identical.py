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


def joint_recording(path, rows=120, dt=0.01):
    """The joint columns of the sample's demo_single.csv with a time column t = step * dt."""
    with open(sample(os.path.join("data", "demo_single.csv"))) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    joints = [i for i, c in enumerate(header) if c.startswith("q_")]
    with open(path, "w") as f:
        f.write(",".join(["t"] + [header[i] for i in joints]) + "\n")
        for k, line in enumerate(lines[1:rows + 1]):
            fields = line.split(",")
            f.write(",".join([repr(k * dt)] + [fields[i] for i in joints]) + "\n")
    return str(path)


def test_demo_from_joints_is_the_cli(tmp_path):
    """segue.demo_from_joints writes `segue demo`'s file byte for byte and returns its --json
    report, with the demonstration as an array."""
    recording = joint_recording(tmp_path / "recording.csv")
    task = segue.Task.load(sample("teacher_diagonal.json"))
    report = segue.demo_from_joints(task, recording, tmp_path / "py.csv", rate=50, cutoff=5)
    code, out, err = segue_cli("demo", sample("teacher_diagonal.json"), recording, "-o",
                               str(tmp_path / "cli.csv"), "--rate", "50", "--cutoff", "5", "--json")
    assert code == 0, err
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    cli = json.loads(out)
    values = report.pop("values")
    assert report.pop("output") == str(tmp_path / "py.csv") and cli.pop("output")
    assert report == cli
    assert values.shape == (report["output_rows"], len(report["columns"]))
    # without an output: nothing written, the same values
    again = segue.demo_from_joints(task, recording, rate=50, cutoff=5)
    assert "output" not in again and (again["values"] == values).all()


def recording_entries():
    with open(os.path.join(CATALOGUE, "catalogue.json")) as f:
        entries = json.load(f)["entries"]
    return [e for e in entries if e["kind"] == "recording" and "file" in e]


@pytest.mark.parametrize("entry", recording_entries(), ids=lambda e: e["name"])
def test_catalogue_bad_recording_raises_input_error(entry):
    path = os.path.join(CATALOGUE, entry["file"])
    expected = entry["stderr"]
    assert expected.startswith("segue demo: error: ")
    expected = expected[len("segue demo: error: "):].replace("{file}", path)
    task = segue.Task.load(sample("teacher_diagonal.json"))
    with pytest.raises(segue.InputError) as caught:
        segue.demo_from_joints(task, path)
    assert str(caught.value) == expected
