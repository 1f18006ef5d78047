"""openral_client.process: where the client's data and the node are found, from a checkout and
from an installed copy of the package (the wheel's layout, bindings/wheel.cmake). The wheel
itself is built, installed outside the checkout and run by scripts/test_wheel.sh."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from domain_holder import hold_in_another_process
from openral_client import process

REPO = Path(__file__).resolve().parents[2]
# What the client reads through process.DATA, relative to it; the wheel installs the same paths.
DATA_FILES = ("config/panda_mobile/robot.yaml", "config/panda_mobile/tasks/pick_kettle.yaml",
              "config/cyclonedds-loopback.xml", "idl/openral_msgs/msg/HalStatus.msg")


def test_a_checkout_is_its_own_data_root():
    assert process.REPO == REPO and process.DATA == REPO
    for rel in DATA_FILES:
        assert (process.DATA / rel).is_file(), rel
    robot = process.DATA / "config" / "panda_mobile" / "robot.yaml"
    model = (robot.parent / yaml.safe_load(robot.read_text())["model"]).resolve()
    assert model == REPO / "sim_backend" / "models" / "panda_mobile.xml" and model.is_file()


def test_an_installed_copy_reads_the_data_installed_beside_it(tmp_path):
    site = tmp_path / "site"
    shutil.copytree(REPO / "client" / "src" / "openral_client", site / "openral_client",
                    ignore=shutil.ignore_patterns("__pycache__"))
    for rel in DATA_FILES:
        (site / "openral_client" / "data" / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / rel, site / "openral_client" / "data" / rel)
    code = ("import json, openral_client.process as p, openral_client.tasks as t\n"
            "print(json.dumps([str(p.REPO), str(p.DATA), str(p.LOOPBACK_CONFIG), str(t.TASKS_DIR),"
            " str(p.default_build_dir())]))")
    env = {k: v for k, v in os.environ.items() if not k.startswith("OPENRAL_")}
    env["PYTHONPATH"] = str(site)
    # -S: no site-packages, whose editable install of the checkout would be found before PYTHONPATH.
    out = subprocess.run([sys.executable, "-S", "-c", code], env=env, cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout
    repo, data, loopback, tasks, build = json.loads(out)
    assert repo == "None" and build == "None"
    assert Path(data) == site / "openral_client" / "data"
    assert Path(loopback) == Path(data) / "config" / "cyclonedds-loopback.xml"
    assert Path(tasks) == Path(data) / "config" / "panda_mobile" / "tasks"


def _fake_node(bin_dir: Path) -> Path:
    bin_dir.mkdir(parents=True)
    exe = bin_dir / process.NODE
    exe.write_text("#!/bin/sh\nexit 0\n")
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    return exe


@pytest.fixture
def no_node_settings(monkeypatch):
    monkeypatch.delenv("OPENRAL_NODE_EXE", raising=False)
    monkeypatch.delenv("OPENRAL_BUILD_DIR", raising=False)


def test_without_a_build_the_node_on_path_is_used(tmp_path, monkeypatch, no_node_settings):
    exe = _fake_node(tmp_path / "bin")
    monkeypatch.setenv("PATH", str(exe.parent))
    monkeypatch.setattr(process, "REPO", None)  # an installed package
    assert process.node_executable() == exe
    monkeypatch.setattr(process, "REPO", tmp_path / "checkout-without-build")
    assert process.node_executable() == exe


def test_a_checkouts_build_comes_before_path(tmp_path, monkeypatch, no_node_settings):
    on_path = _fake_node(tmp_path / "bin")
    built = _fake_node(tmp_path / "checkout" / "build" / "hal_node")
    monkeypatch.setenv("PATH", str(on_path.parent))
    monkeypatch.setattr(process, "REPO", tmp_path / "checkout")
    assert process.node_executable() == built


def test_a_named_build_or_node_is_never_replaced_by_path(tmp_path, monkeypatch, no_node_settings):
    monkeypatch.setenv("PATH", str(_fake_node(tmp_path / "bin").parent))
    with pytest.raises(FileNotFoundError, match="is not built"):
        process.node_executable(tmp_path / "empty-build")
    monkeypatch.setenv("OPENRAL_BUILD_DIR", str(tmp_path / "empty-build"))
    with pytest.raises(FileNotFoundError, match="is not built"):
        process.node_executable()
    monkeypatch.setenv("OPENRAL_NODE_EXE", str(tmp_path / "nope"))
    with pytest.raises(FileNotFoundError, match="nope is not built"):
        process.node_executable()


def test_no_node_anywhere_is_a_typed_refusal(tmp_path, monkeypatch, no_node_settings):
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setattr(process, "REPO", None)
    with pytest.raises(FileNotFoundError, match="no panda_mobile_hal is on PATH"):
        process.node_executable()


def test_fresh_domain_skips_an_id_another_process_holds(tmp_path, monkeypatch):
    # Two suites, an openral-eval or a Ray actor on one host: the id another process reserved
    # is not handed out, even when this process's count arrives at it.
    monkeypatch.setenv("OPENRAL_DOMAIN_DIR", str(tmp_path))
    monkeypatch.setenv("OPENRAL_TEST_DOMAIN", "100")
    monkeypatch.setattr(process, "_next", iter(range(0, 10**6)))
    monkeypatch.setattr(process, "_held_domains", type(process._held_domains)())
    holder, held = hold_in_another_process(102)
    try:
        assert held == "102"
        got = [process.fresh_domain() for _ in range(3)]
        assert got == [101, 103, 104]  # 102 skipped; each of ours held while we may use it
        assert all((tmp_path / f"{d}.lock").exists() for d in got)
    finally:
        holder.kill()
        holder.wait()
    # Only the last _HELD_DOMAINS stay held: a long session does not use up the range.
    for _ in range(2 * process._HELD_DOMAINS):
        process.fresh_domain()
    assert len(process._held_domains) == process._HELD_DOMAINS


_STARTER = """
import sys
from openral_client import process
node = process.start_node(sys.argv[1], int(sys.argv[2]), "--lockstep", stdout=open(sys.argv[3], "w"))
print(node.pid, flush=True)
sys.stdin.read()
"""


def _running(pid: int) -> bool:
    """pid is a process that has not exited (a zombie has: its parent has not reaped it yet)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


def test_a_node_stops_by_itself_when_the_client_that_started_it_dies(build_dir, tmp_path):
    # A policy killed mid-run (SIGKILL, an abort) must not leave its node answering on a domain
    # that its reservation no longer holds.
    log = tmp_path / "node.log"
    starter = subprocess.Popen([sys.executable, "-c", _STARTER, str(build_dir), str(process.fresh_domain()), str(log)],
                               stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=process.loopback_env())
    try:
        node = int(starter.stdout.readline())
        deadline = time.monotonic() + 20
        while "until signalled" not in log.read_text() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert _running(node), log.read_text()
        starter.kill()
        starter.wait()
        while _running(node) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _running(node), "the node outlived its client"
        assert "exited: stopping" in log.read_text() and "conservation ok" in log.read_text(), log.read_text()
    finally:
        starter.kill()
        starter.wait()
