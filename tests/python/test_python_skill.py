"""Skills written in Python (segue.Skill) in a task: trained and run in process."""
import json

import numpy as np
import pytest

import segue
from conftest import PICK, sample


class Gripper(segue.Skill):
    """segue.gripper's behaviour (no velocity limit) in Python: the configured target's joints."""

    id = "py.gripper"
    version = "1.0.0"
    channels = [segue.Channel("joints", "euclidean", 6, "target")]

    def __init__(self, config):
        super().__init__(config)
        self.target = np.array(config["targets"][config["target"]], dtype=float)
        self.calls = 0

    def evaluate(self, state, phase):
        assert state.shape == (6,) and 0.0 <= phase <= 1.0
        self.calls += 1
        return self.target


def manifest_with(plugin, epochs=80):
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    for skill in manifest["skills"]:
        if skill["plugin"] == "segue.gripper":
            skill["plugin"] = plugin
    manifest["training"]["epochs"] = epochs
    return manifest


def test_a_python_skill_trains_and_runs_like_the_plugin():
    plugin_task = segue.Task.from_dict(manifest_with("segue.gripper"), PICK)
    python_task = segue.Task.from_dict(manifest_with("py.gripper"), PICK, skills=[Gripper])
    plugin_model, python_model = plugin_task.train(seed=4), python_task.train(seed=4)
    # The same outputs give the same learned weights; only the fingerprint (ids, versions) differs.
    assert python_model.to_dict()["weights"] == plugin_model.to_dict()["weights"]
    assert python_model.fingerprint["skills"][2]["plugin"] == "py.gripper"
    assert python_model.fingerprint["skills"][2]["plugin_version"] == "1.0.0"
    a, b = plugin_task.run(plugin_model), python_task.run(python_model)
    assert b.ok and b.completed == a.completed
    assert np.array_equal(a.q, b.q)
    c = segue.Controller(python_task, python_model)
    c.reset()
    q = c.q0.copy()
    for t in range(c.planned_steps):
        q = q + c.step(q, t * c.dt) * c.dt
    assert np.array_equal(q, b.q[-1])


def test_python_skills_are_never_listed():
    assert not any(s["id"].startswith("py.") for s in segue.plugins()["skills"])


def test_a_bad_config_is_an_input_error_at_the_pointer():
    manifest = manifest_with("py.gripper")
    manifest["skills"][2]["config"]["target"] = "half"
    with pytest.raises(segue.InputError, match=r"/skills/2/config: py.gripper: KeyError"):
        segue.Task.from_dict(manifest, PICK, skills=[Gripper])


def test_an_unknown_python_id_is_the_missing_plugin_error():
    with pytest.raises(segue.InputError, match=r"/skills/2/plugin: no skill 'py.gripper' was found"):
        segue.Task.from_dict(manifest_with("py.gripper"), PICK)


class Failing(Gripper):
    id = "py.failing"

    def evaluate(self, state, phase):
        raise ZeroDivisionError("no way")


class WrongSize(Gripper):
    id = "py.wrong_size"

    def evaluate(self, state, phase):
        return [0.0, 1.0]


class BadChannels(Gripper):
    id = "py.bad_channels"
    channels = [("joints", "hyperbolic", 6)]


@pytest.mark.parametrize("cls,message", [
    (Failing, r"py.failing: evaluate raised ZeroDivisionError: no way"),
    (WrongSize, r"py.wrong_size: evaluate returned 2 values, its channels need 6"),
])
def test_a_failing_python_skill_is_a_plugin_error(cls, message):
    task = segue.Task.from_dict(manifest_with(cls.id), PICK, skills=[cls])
    with pytest.raises(segue.PluginError, match=message):
        task.train()
    # In a run the executor excludes the failing skill (the others take over) and says so.
    result = task.run(manual=True)
    assert result.metrics["excluded"] or not result.ok
    assert cls.id in json.dumps(result.metrics)


def test_bad_channels_and_not_a_skill():
    with pytest.raises(segue.PluginError, match="geometry 'hyperbolic'"):
        segue.Task.from_dict(manifest_with(BadChannels.id), PICK, skills=[BadChannels])
    with pytest.raises(TypeError, match="not a subclass of segue.Skill"):
        segue.Task.from_dict(manifest_with("py.gripper"), PICK, skills=[dict])


def test_python_skill_exceptions_in_a_controller_never_crash():
    task = segue.Task.from_dict(manifest_with(Failing.id), PICK, skills=[Failing])
    c = segue.Controller.manual(task)
    c.reset()
    q = c.q0.copy()
    for t in range(5):
        q = q + c.step(q, t * c.dt) * c.dt
    assert np.isfinite(q).all()


def test_a_controller_keeps_its_python_skills_alive():
    import gc

    task = segue.Task.from_dict(manifest_with("py.gripper", 30), PICK, skills=[Gripper])
    model = task.train()
    controller = segue.Controller(task, model)
    del task, model
    gc.collect()
    controller.reset()
    q = controller.q0.copy()
    for t in range(30):
        q = q + controller.step(q, t * controller.dt) * controller.dt
    assert controller.ok and np.isfinite(q).all()
    del controller
    gc.collect()  # the skills (and the class's last reference from the task) go with it
