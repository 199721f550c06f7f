"""Segue from Python: train, run and step blended robot skills (docs/python.md).

The C++ SDK behind the same calls as the ``segue`` command: files written from here (model files,
trajectory.csv, metrics.json, report.html) are byte for byte the command's for the same inputs.

    import segue
    task = segue.Task.load("samples/pick_and_place/teacher_diagonal.json")
    model = task.train(seed=0)
    result = task.run(model)
    controller = segue.Controller(task, model)

Errors are exceptions carrying the command's one-line messages (file and JSON pointer):
InputError (bad input, exit 2 of ``segue``), PluginError (a misbehaving plugin, exit 3) and
TaskFailed (a failed check or a stopped run, exit 1), all subclasses of segue.Error.
"""

from typing import Any, NamedTuple, Sequence

from ._segue import (  # noqa: F401  (the package's API)
    Controller,
    Error,
    InputError,
    Model,
    PluginError,
    RunResult,
    Task,
    TaskFailed,
    __version__,
    demo_from_joints,
    fit,
    plugins,
)

__all__ = [
    "Channel",
    "Controller",
    "Error",
    "InputError",
    "Model",
    "PluginError",
    "RunResult",
    "Skill",
    "Task",
    "TaskFailed",
    "__version__",
    "demo_from_joints",
    "fit",
    "plugins",
]


class Channel(NamedTuple):
    """One output channel of a Python skill, as a plugin's descriptor declares it.

    geometry: "euclidean", "unit_quaternion" (dim 4, w x y z) or "unit_vector" (dim 2 or 3);
    level: "target" (evaluate returns the desired point, dim values) or "velocity" (a tangent
    rate per second).
    """

    name: str
    geometry: str
    dim: int
    level: str = "target"


class Skill:
    """A skill written in Python, for prototyping (docs/python.md, "Python skills").

    Subclass it, set ``id`` (reverse-DNS, e.g. "py.reach") and ``channels`` (a list of Channel,
    as a class attribute or set in ``__init__`` from the config), and implement ``evaluate``.
    Give the classes to Task.load(..., skills=[MySkill]); a manifest skill whose "plugin" is the
    id is then made as ``MySkill(config)`` with the entry's config (a dict).

    Not real-time: every call takes the GIL and allocates. Python skills run in training, runs and
    controllers of this process only; they are never scanned, isolated or listed by
    segue.plugins(). To ship a skill, write a plugin (docs/writing-a-skill.md): the C ABI stays the
    one way to ship one.

    A ValueError, KeyError or TypeError raised by ``__init__`` is a bad config (segue.InputError
    naming /skills/N/config); an exception raised by ``evaluate`` is the skill failing
    (segue.PluginError in training; in a run the executor excludes the skill or stops).
    """

    id: str = ""
    name: str = ""
    version: str = "0.1.0"
    description: str = ""
    channels: Sequence[Channel] = ()

    def __init__(self, config: dict) -> None:
        self.config = config

    def evaluate(self, state: Any, phase: float) -> Any:
        """The outputs for the current values of the channels' quantities.

        state: a NumPy array, the bound quantities' values concatenated in channel order;
        phase: s in [0, 1]. Returns the outputs concatenated in channel order (an array or list
        of numbers): a target-level channel its desired point, a velocity-level one its rate.
        """
        raise NotImplementedError(f"{type(self).__name__}.evaluate")

    def reset(self) -> None:
        """Back to the state right after creation (called before every run)."""

