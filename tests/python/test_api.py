"""Every entry of the segue package, on the pick-and-place sample and small tasks."""
import json
import os
import threading

import numpy as np
import pytest

import segue
from conftest import PICK, sample, segue_cli


def test_version_and_exports():
    assert segue.__version__.count(".") == 2
    for name in ["Task", "Model", "RunResult", "Controller", "Skill", "Channel", "plugins", "fit",
                 "Error", "InputError", "PluginError", "TaskFailed"]:
        assert hasattr(segue, name), name
    assert issubclass(segue.InputError, segue.Error) and issubclass(segue.InputError, ValueError)
    assert issubclass(segue.PluginError, segue.Error) and issubclass(segue.TaskFailed, segue.Error)


def test_plugins_lists_the_bundled_skills_like_the_cli():
    found = segue.plugins()
    ids = {s["id"] for s in found["skills"]}
    assert {"segue.ds_mlp", "segue.gripper", "segue.vmp"} <= ids
    code, out, err = segue_cli("plugins", "--json")
    assert code == 0, err
    cli = json.loads(out)
    assert [s["id"] for s in found["skills"]] == [s["id"] for s in cli["skills"]]
    assert found["rejected"] == cli["rejected"]


def test_plugins_reports_a_rejected_library(tmp_path):
    bad = tmp_path / "libnot_a_plugin.so"
    bad.write_bytes(b"\x7fELF garbage")
    found = segue.plugins([str(bad)])
    assert any(r["library"] == str(bad) and r["reason"] for r in found["rejected"])


def test_task_load_validate_and_names():
    task = segue.Task.load(sample("teacher_diagonal.json"))
    v = task.validate()
    assert v["valid"] and v["skills"] == 4 and v["quantities"] == 3 and v["samples"] > 100
    code, out, _ = segue_cli("validate", sample("teacher_diagonal.json"), "--json")
    assert code == 0 and json.loads(out) == v
    assert task.skill_names == ["pick", "place", "close", "open"]
    assert sorted(task.quantity_names) == ["gripper.joints", "wrist.orientation", "wrist.position"]
    assert task.dof == 10 and len(task.joint_names) == 10 and task.q0.shape == (10,)
    assert task.dt == pytest.approx(0.01)


def test_task_from_dict_is_the_file_task():
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    manifest["training"]["epochs"] = 50
    task = segue.Task.from_dict(manifest, PICK)
    assert task.validate()["samples"] == segue.Task.load(sample("teacher_diagonal.json")).validate()["samples"]
    model = task.train(seed=1)
    assert model.epochs >= 50 and np.isfinite(model.final_loss)
    with pytest.raises(segue.InputError, match="made from a dict"):
        task.report(PICK)


def test_from_dict_errors_name_the_pointer():
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    manifest["execution"]["steps"] = "many"
    with pytest.raises(segue.InputError, match=r"<dict>: /execution/steps: expected an integer, found a string"):
        segue.Task.from_dict(manifest, PICK)
    with pytest.raises(TypeError):
        segue.Task.from_dict({"robot": object()}, PICK)
    deep = {}
    node = deep
    for _ in range(200):
        node["a"] = {}
        node = node["a"]
    with pytest.raises(segue.InputError, match="manifest: Out of range float values"):
        segue.Task.from_dict({"name": float("nan")}, PICK)
    with pytest.raises(segue.InputError, match="nested deeper than 128 levels"):
        segue.Task.from_dict(deep, PICK)


def test_variables_as_dict_and_unknown_variable(tmp_path):
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    manifest["variables"] = {"steps": 400}
    manifest["execution"]["steps"] = "$steps"
    task = segue.Task.from_dict(manifest, PICK, {"steps": 120})
    assert task.variables == {"steps": 120}
    with pytest.raises(segue.InputError, match="no variable 'stepz' to set"):
        segue.Task.from_dict(manifest, PICK, {"stepz": 1})


@pytest.fixture(scope="module")
def short_task_and_model():
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    manifest["training"]["epochs"] = 60
    task = segue.Task.from_dict(manifest, PICK)
    return task, task.train()


def test_train_progress_and_model_roundtrip(tmp_path, short_task_and_model):
    task, _ = short_task_and_model
    seen = []
    model = task.train(seed=2, progress=lambda stage, epoch, epochs, loss: seen.append((stage, epoch, epochs, loss)))
    assert seen and seen[-1][1] == seen[-1][2] and all(np.isfinite(s[3]) for s in seen)
    assert model.type == "diagonal" and model.loss_history.shape == (model.epochs,)
    assert isinstance(model.diagnostics, dict) and isinstance(model.warnings, list)
    path = tmp_path / "m.json"
    model.save(path)
    again = segue.Model.load(path, task)
    assert again.fingerprint == model.fingerprint and again.to_dict() == model.to_dict()
    w = again.skill_weights(np.linspace(0, 1, 5))
    assert w.shape == (5, 4) and np.allclose(w, model.skill_weights(np.linspace(0, 1, 5)))


def test_checkpoints_and_resume(tmp_path, short_task_and_model):
    task, _ = short_task_and_model
    whole = task.train(seed=5)
    whole.save(tmp_path / "whole.json")
    stop_at = 25

    def stop(stage, epoch, epochs, loss):
        if epoch == stop_at:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        task.train(seed=5, progress=stop, checkpoint=tmp_path / "ckpt.json", checkpoint_every=10)
    assert (tmp_path / "ckpt.json").exists()
    resumed = task.train(seed=5, resume=tmp_path / "ckpt.json")
    resumed.save(tmp_path / "resumed.json")
    assert (tmp_path / "resumed.json").read_bytes() == (tmp_path / "whole.json").read_bytes()
    with pytest.raises(segue.InputError):
        task.train(resume=tmp_path / "whole.json")  # a model file is no checkpoint


def test_progress_exception_stops_training(short_task_and_model):
    task, _ = short_task_and_model

    def stop(stage, epoch, epochs, loss):
        if epoch == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        task.train(progress=stop)


def test_run_result_arrays(short_task_and_model, tmp_path):
    task, model = short_task_and_model
    result = task.run(model)
    assert result.ok and result.completed == 400 and result.mode == "blended"
    assert set(result.trajectory) == set(task.quantity_names)
    assert result.trajectory["wrist.position"].shape == (400, 2)
    assert result.trajectory["gripper.joints"].shape == (400, 6)
    assert set(result.weights) == set(task.skill_names) and result.weights["pick"].shape == (400,)
    assert result.q.shape == (400, 10) and result.qdot.shape == (400, 10) and result.phase[-1] == 1.0
    assert not result.trajectory["wrist.position"].flags.writeable
    assert set(result.checks) >= {"pick_distance"} and "pass" in result.checks["pick_distance"]
    assert result.metrics["steps"] == 400
    short = task.run(model, steps=50)
    assert short.completed == 50 and short.metrics["planned_steps"] == 50
    assert task.run(model).completed == 400  # the override is for that run only
    manual = task.run(manual=True)
    assert manual.mode == "manual" and manual.completed > 0
    with pytest.raises(ValueError):
        task.run()
    result.write(tmp_path / "run")
    assert (tmp_path / "run" / "trajectory.csv").exists() and (tmp_path / "run" / "metrics.json").exists()


def test_arrays_outlive_the_result(short_task_and_model):
    task, model = short_task_and_model
    position = task.run(model).trajectory["wrist.position"]
    import gc
    gc.collect()
    assert np.isfinite(position).all() and position.shape == (400, 2)


def test_check_raises_task_failed(short_task_and_model):
    task, model = short_task_and_model
    result = task.run(model, steps=3)  # too short to reach the pick
    assert not result.passed
    with pytest.raises(segue.TaskFailed, match="check '.*' failed"):
        result.check()


def test_report_writes_html(tmp_path):
    task = segue.Task.load(sample("teacher_baseline.json"))
    model = task.train()
    model.save(tmp_path / "m.json")
    task.run(model).write(tmp_path / "run")
    path = task.report(tmp_path / "run", tmp_path / "m.json")
    with open(path) as f:
        assert path.endswith("report.html") and "<svg" in f.read()


def test_controller_steps_like_the_run(short_task_and_model):
    task, model = short_task_and_model
    run = task.run(model)
    c = segue.Controller(task, model)
    assert c.dof == 10 and c.planned_steps == 400 and c.skill_names == task.skill_names
    c.reset()
    q = c.q0.copy()
    out = np.empty(c.dof)
    for t in range(c.planned_steps):
        qdot = c.step(q, t * c.dt, out=out) if t % 2 else c.step(q, t * c.dt)
        assert c.ok
        q = q + qdot * c.dt
    assert c.finished
    assert np.array_equal(q, run.q[-1])
    assert c.skill_weight("pick") == pytest.approx(run.weights["pick"][-1])
    # The quantities at the q the last step measured: the run's row before its last motion.
    assert np.array_equal(c.quantity("wrist.position"), run.trajectory["wrist.position"][-2])
    with pytest.raises(ValueError, match="no skill 'grab'"):
        c.skill_weight("grab")
    with pytest.raises(ValueError):
        c.step(np.zeros(3), 0.0)
    with pytest.raises(ValueError):
        c.reset(np.zeros(3))
    bad = c.step(np.full(10, np.nan), 0.0)  # a fault never raises: zero command, status names it
    assert not c.ok and not bad.any() and c.status["fault"] != "none"
    manual = segue.Controller.manual(task)
    manual.reset(task.q0)
    assert manual.step(task.q0, 0.0).shape == (10,)


def test_controller_outlives_its_task():
    task = segue.Task.load(sample("teacher_baseline.json"))
    model = task.train()
    c = segue.Controller(task, model)
    del task, model
    import gc
    gc.collect()
    c.reset()
    q = c.q0.copy()
    for t in range(20):
        q = q + c.step(q, t * c.dt) * c.dt
    assert c.ok and np.isfinite(q).all()


def test_training_releases_the_gil():
    import time
    with open(sample("teacher_diagonal.json")) as f:
        manifest = json.load(f)
    manifest["training"]["epochs"] = 1000
    task = segue.Task.from_dict(manifest, PICK)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.02)
        start = time.perf_counter()
        model = task.train()
        end = time.perf_counter()
    finally:
        done.set()
        counter.join()
    # The counting thread ran while the training did: ticks in the middle of [start, end], 30 % of
    # the training from either end. Had the training held the GIL, the thread could have run only
    # just before the call and just after it (a switch interval, 5 ms, more on a loaded machine):
    # none in the middle (checked with a C++ call that holds the GIL, _bench_cpp_replay).
    duration = end - start
    assert duration > 0.15, "the training is too short for the test"
    inside = [t for t in ticks if start + 0.3 * duration < t < end - 0.3 * duration]
    assert len(inside) > 1000, (len(inside), duration)


def test_fit_learns_a_vmp(tmp_path):
    t = np.linspace(0.0, 1.0, 60)
    values = np.stack([np.sin(t * np.pi), t * t], axis=1)
    learned = segue.fit("segue.vmp", [(t, values), {"time": t, "values": values + 0.01}],
                        {"dim": 2, "kernels": 10})
    assert isinstance(learned, dict) and learned
    with pytest.raises(segue.InputError, match="demos\\[0\\]"):
        segue.fit("segue.vmp", [(t, values[:, :1])], {"dim": 2, "kernels": 10})
    with pytest.raises(segue.InputError, match="cannot learn from demonstrations"):
        with open(sample("teacher_diagonal.json")) as f:
            gripper = json.load(f)["skills"][2]["config"]
        segue.fit("segue.gripper", [(t, values)], gripper)
    with pytest.raises(segue.InputError, match=r"demos\[0\]: time has 1 samples and values the shape \(\)"):
        segue.fit("segue.vmp", [(1, 2)], {"dim": 2, "kernels": 10})
    with pytest.raises(segue.InputError, match="no skill 'segue.vpm'"):
        segue.fit("segue.vpm", [(t, values)])
