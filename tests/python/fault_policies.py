"""Policies that break the machinery on purpose, once per run: the scripted pick, until step
STEP of the episode with seed SEED, where it SIGKILLs its node or its own process, or raises.
"Once" is a marker file created with O_EXCL under OPENRAL_FAULT_MARKS (a directory each test
run makes), so the episode's rerun, in this process or another one (a Ray actor), goes through.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path

from openral_client.policies import BatchedScriptedPick, ScriptedPick

SEED = int(os.environ.get("OPENRAL_FAULT_SEED", "41"))
STEP = 40


def first_time(name: str) -> bool:
    try:
        os.close(os.open(Path(os.environ["OPENRAL_FAULT_MARKS"]) / name, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        return True
    except FileExistsError:
        return False


def my_nodes(namespace: str = "") -> list[int]:
    """The panda_mobile_hal processes this process started (under `namespace`, if given)."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            cmd = (d / "cmdline").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        if ppid == os.getpid() and cmd and cmd[0].endswith(b"panda_mobile_hal") and namespace.encode() in b" ".join(cmd):
            out.append(int(d.name))
    return out


class _Counting(ScriptedPick):
    def reset(self, seed=None) -> None:
        super().reset(seed)
        self.seed, self.steps = seed, 0

    def __call__(self, obs):
        self.steps += 1
        if self.seed == SEED and self.steps == STEP:
            self.fault()
        return super().__call__(obs)


class KillNodeOnce(_Counting):
    def fault(self) -> None:
        if first_time(f"node-{os.environ.get('OPENRAL_FAULT_TAG', '')}"):
            for pid in my_nodes():
                os.kill(pid, signal.SIGKILL)


class KillSelfOnce(_Counting):
    def fault(self) -> None:
        if first_time(f"self-{os.environ.get('OPENRAL_FAULT_TAG', '')}"):
            os.kill(os.getpid(), signal.SIGKILL)


class Raises(_Counting):
    def fault(self) -> None:
        raise ValueError(f"a policy bug at step {STEP} of seed {SEED}")


class BatchedKillNodeOnce(BatchedScriptedPick):
    """Batched: kills the node of the env whose episode has seed SEED, at its step STEP."""

    def reset_env(self, index: int, seed=None) -> None:
        super().reset_env(index, seed)
        if seed == SEED:
            self.victim, self.steps = index, 0

    def __call__(self, obs):
        self.steps = getattr(self, "steps", 0) + 1
        victim = getattr(self, "victim", None)
        if victim is not None and self.steps == STEP and first_time("batched-node"):
            for pid in my_nodes(f"/robot{victim + 1}"):
                os.kill(pid, signal.SIGKILL)
        return super().__call__(obs)


class BatchedKillEnvActorOnce(BatchedKillNodeOnce):
    """For a Ray policy actor: SIGKILLs the env actor (the parent of the node under that env's
    namespace, among this run's nodes: those with this OPENRAL_FAULT_MARKS) whose episode has seed
    SEED, at its step STEP."""

    def __call__(self, obs):
        self.steps = getattr(self, "steps", 0) + 1
        victim = getattr(self, "victim", None)
        if victim is not None and self.steps == STEP and first_time("batched-actor"):
            mark = f"OPENRAL_FAULT_MARKS={os.environ['OPENRAL_FAULT_MARKS']}".encode()
            for d in Path("/proc").iterdir():
                try:
                    cmd = (d / "cmdline").read_bytes().split(b"\0")
                    if cmd[0].endswith(b"panda_mobile_hal") and f"/robot{victim + 1}".encode() in cmd and \
                            mark in (d / "environ").read_bytes().split(b"\0"):
                        os.kill(int((d / "stat").read_text().rsplit(")", 1)[1].split()[1]), signal.SIGKILL)
                except (OSError, IndexError, ValueError):
                    continue
        return BatchedScriptedPick.__call__(self, obs)


class BatchedKillSelfOnce(BatchedKillNodeOnce):
    """For a Ray policy actor: SIGKILLs its own process at step STEP of the episode with seed SEED."""

    def __call__(self, obs):
        self.steps = getattr(self, "steps", 0) + 1
        if getattr(self, "victim", None) is not None and self.steps == STEP and first_time("batched-self"):
            os.kill(os.getpid(), signal.SIGKILL)
        return BatchedScriptedPick.__call__(self, obs)
