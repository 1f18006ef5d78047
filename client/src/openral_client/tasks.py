"""A task as data: when an episode succeeds, fails or runs out of time, read from a YAML file.

  task = Task.load("config/panda_mobile/tasks/pick_kettle.yaml")
  check = task.checker()          # one per episode
  check.update(obs)               # every observation, the reset one first
  check.success, check.failure    # terminated = success or failure

A condition compares one component of one observation key with a value:
`{key: obj_pos, index: 2, op: ">=", value: 0.10, relative: initial}` is "the kettle is at least
10 cm above where it was in the episode's first observation". Success needs every `success.all`
condition to hold for `success.hold_steps` consecutive observations; failure is any
`failure.any` condition holding once. Standard library and PyYAML only.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass, field
from pathlib import Path

from openral_client.process import DATA

TASKS_DIR = DATA / "config" / "panda_mobile" / "tasks"
_OPS = {">=": operator.ge, ">": operator.gt, "<=": operator.le, "<": operator.lt}


@dataclass(frozen=True)
class Condition:
    key: str
    index: int
    op: str
    value: float
    relative: str = "absolute"  # or "initial"

    @staticmethod
    def parse(node: dict) -> Condition:
        c = Condition(key=str(node["key"]), index=int(node.get("index", 0)), op=str(node["op"]),
                      value=float(node["value"]), relative=str(node.get("relative", "absolute")))
        if c.op not in _OPS:
            raise ValueError(f"condition on {c.key}: op {c.op!r} is not one of {', '.join(_OPS)}")
        if c.relative not in ("absolute", "initial"):
            raise ValueError(f"condition on {c.key}: relative must be 'absolute' or 'initial', not {c.relative!r}")
        return c

    def measure(self, obs: dict, initial: dict) -> float:
        x = float(obs[self.key][self.index])
        return x - float(initial[self.key][self.index]) if self.relative == "initial" else x

    def holds(self, obs: dict, initial: dict) -> bool:
        return self.holds_at(self.measure(obs, initial))

    def holds_at(self, measure: float) -> bool:
        """Whether the condition holds for a measure() already taken."""
        return _OPS[self.op](measure, self.value)


@dataclass(frozen=True)
class Task:
    name: str
    description: str
    max_episode_steps: int | None
    success: tuple[Condition, ...]
    hold_steps: int
    failure: tuple[Condition, ...] = ()

    @staticmethod
    def load(path: Path | str) -> Task:
        """A task file, or the name of one in config/panda_mobile/tasks/ ("pick_kettle")."""
        import yaml

        p = Path(path)
        if not p.suffix and not p.exists():
            p = TASKS_DIR / f"{path}.yaml"
        doc = yaml.safe_load(p.read_text())
        success = doc.get("success") or {}
        steps = doc.get("max_episode_steps")
        task = Task(name=str(doc.get("name", p.stem)), description=str(doc.get("description", "")),
                    max_episode_steps=int(steps) if steps is not None else None,
                    success=tuple(Condition.parse(c) for c in success.get("all", [])),
                    hold_steps=int(success.get("hold_steps", 1)),
                    failure=tuple(Condition.parse(c) for c in (doc.get("failure") or {}).get("any", [])))
        if not task.success:
            raise ValueError(f"{p}: a task needs at least one success condition")
        if task.hold_steps < 1:
            raise ValueError(f"{p}: success.hold_steps must be >= 1")
        return task

    @property
    def keys(self) -> set[str]:
        """The observation keys the task reads."""
        return {c.key for c in self.success + self.failure}

    def checker(self) -> TaskCheck:
        return TaskCheck(self)


@dataclass
class TaskCheck:
    """One episode's progress against a Task."""

    task: Task
    initial: dict | None = None
    held: int = 0                 # consecutive observations with every success condition true
    steps: int = 0                # observations after the initial one
    success: bool = False
    failure: bool = False
    best: dict = field(default_factory=dict)  # condition key/index -> the largest measure seen

    def update(self, obs: dict) -> None:
        """Feed the next observation (the episode's first one sets the reference)."""
        if self.initial is None:
            self.initial = {k: list(map(float, obs[k])) for k in self.task.keys}
        else:
            self.steps += 1
        measures = [c.measure(obs, self.initial) for c in self.task.success]
        for c, m in zip(self.task.success, measures):
            name = f"{c.key}[{c.index}]"
            self.best[name] = max(self.best.get(name, m), m)
        if all(c.holds_at(m) for c, m in zip(self.task.success, measures)):
            self.held += 1
        else:
            self.held = 0
        self.success = self.success or self.held >= self.task.hold_steps
        self.failure = self.failure or (not self.success and any(c.holds(obs, self.initial) for c in self.task.failure))

    @property
    def terminated(self) -> bool:
        return self.success or self.failure

    @property
    def truncated(self) -> bool:
        limit = self.task.max_episode_steps
        return not self.terminated and limit is not None and self.steps >= limit
