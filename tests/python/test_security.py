"""DDS Security with SROS2's conventions, over the wire: the real node and real client processes
(tests/python/secure_peer.py runs the demo's HalClient), a keystore from scripts/keystore.sh.

Under ROS_SECURITY_STRATEGY=Enforce: an unauthenticated participant neither discovers nor
commands the node, /observer's writers are refused, /teleop moves the base but cannot send
chunks, and a missing, expired, tampered or wrongly signed file stops the node at start with a
message naming the file and the reason. Permissive without a keystore runs unsecured and warns.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

import pytest
from conftest import REPO, child_env
from openral_client.process import fresh_domain, hal_node
from openral_client.sros2_qos import security_env

KEYSTORE_SH = REPO / "scripts" / "keystore.sh"
PEER = Path(__file__).with_name("secure_peer.py")
NODE_ENCLAVE = "enclaves/panda_mobile_hal"
COMMAND_TOPICS = sorted([
    "rt/openral/safe_action/joint_position", "rt/openral/safe_action/cartesian_delta",
    "rt/openral/safe_action/gripper_position", "rt/openral/safe_action/body_twist",
    "rt/openral/safe_action", "rt/cmd_vel"])


def make_keystore(path: Path, **env: str) -> Path:
    subprocess.run(["bash", str(KEYSTORE_SH), str(path)], check=True, capture_output=True, env=child_env(**env))
    return path


@pytest.fixture(scope="session")
def keystore(tmp_path_factory) -> Path:
    """One keystore per session: key generation is the expensive part."""
    return make_keystore(tmp_path_factory.mktemp("sros2") / "keystore")


@pytest.fixture(scope="session")
def foreign_keystore(tmp_path_factory) -> Path:
    """Same layout and names, another CA: its files are 'wrongly signed' for `keystore`."""
    return make_keystore(tmp_path_factory.mktemp("sros2_foreign") / "keystore")


def secure_env(keystore: Path | None, strategy: str = "Enforce", **extra: str) -> dict:
    env = child_env()
    if keystore is not None:
        env.update(security_env(keystore, strategy))
    env.update(extra)
    return env


@contextmanager
def secure_node(build_dir, domain, keystore, strategy="Enforce", backend="twin", cameras="none"):
    """`cameras` None: node.yaml's selection (a MuJoCo node renders its default cameras)."""
    with hal_node(build_dir, domain, "--backend", backend, "--rate", "50",
                  env=secure_env(keystore, strategy), cameras=cameras) as proc:
        yield proc


def peer(domain: int, env: dict, *args: str, timeout: float = 60) -> dict:
    """Run one client process to completion; its JSON report."""
    done = subprocess.run([sys.executable, str(PEER), "--domain", str(domain), *args], env=env,
                          capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def graph_probe(build_dir: Path, domain: int, seconds: float = 4) -> subprocess.Popen:
    """What a plain participant discovers: remote participants and endpoint topics (JSON)."""
    return subprocess.Popen([str(build_dir / "tests" / "cpp" / "tools" / "graph_probe"), "--domain", str(domain),
                             "--seconds", str(seconds)], env=secure_env(None), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def report(proc: subprocess.Popen) -> dict:
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, out + err
    return json.loads(out.strip().splitlines()[-1])


def test_policy_enclave_commands_the_secured_node(build_dir, keystore):
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore) as node:
        r = peer(domain, secure_env(keystore), "--enclave", "/policy", "--traces", "0.3", "--seconds", "2")
        assert node.poll() is None
    assert r["refused"] == [] and r["matched"], r
    assert r["status"]["applied"] > 0
    assert r["base_x_last"] - r["base_x_first"] > 0.2, r  # 0.3 m/s for ~2 s


def test_policy_enclave_gets_the_images_of_a_secured_mujoco_node_with_its_default_cameras(build_dir, keystore):
    """Camera topics come from the one topic table, so the keystore grants them: the node's
    enclave may create its image writers and /policy may read them."""
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore, backend="mujoco", cameras=None) as node:
        r = peer(domain, secure_env(keystore), "--enclave", "/policy", "--traces", "0.2", "--seconds", "3",
                 "--cameras", "robot0_eye_in_hand,robot0_agentview_left")
        assert node.poll() is None
    assert r["refused"] == [] and r["matched"], r
    assert r["status"]["applied"] > 0
    # 20 Hz cameras on a 50 Hz tick (every 3rd tick, 2.5 rounded: 16.7 Hz) for about 3 s.
    assert all(n >= 20 for n in r["frames"].values()) and len(r["frames"]) == 2, r


def test_unauthenticated_participant_neither_discovers_nor_commands(build_dir, keystore):
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore):
        seen = report(graph_probe(build_dir, domain, seconds=3))  # alone: the intruder's own endpoints are public
        intruder = peer(domain, secure_env(None), "--match-timeout", "3", "--cmd-vel", "0.5",
                        "--traces", "0.5", "--seconds", "3")
        # Afterwards an enclave with credentials reads the node's state: alive, never commanded.
        after = peer(domain, secure_env(keystore), "--enclave", "/observer", "--match-timeout", "0", "--seconds", "1.5")
    # The node's participant announcement (SPDP) stays visible, as DDS Security needs it to start
    # a handshake; none of its readers or writers is (SEDP is protected).
    assert seen["writers"] == [] and seen["readers"] == [], seen
    assert not intruder["matched"], intruder
    assert intruder["joint_states"] == 0 and intruder["status"] is None, intruder
    assert intruder["traces_sent"] > 0
    assert after["joint_states"] > 20, after
    assert after["base_x_max_abs"] < 1e-9, after
    assert after["status"]["received"] == 0 and after["status"]["cmd_vel_received"] == 0, after


def test_observer_writers_are_refused(build_dir, keystore):
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore):
        r = peer(domain, secure_env(keystore, ROS_SECURITY_ENCLAVE_OVERRIDE="/observer"),
                 "--cmd-vel", "0.5", "--traces", "0.5", "--seconds", "2")
    assert r["refused"] == COMMAND_TOPICS, r
    assert r["joint_states"] > 0 and r["base_x_max_abs"] < 1e-9, r  # reads, but nothing moved
    assert r["status"]["received"] == 0 and r["status"]["cmd_vel_received"] == 0


def test_teleop_moves_the_base_but_cannot_send_chunks(build_dir, keystore):
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore):
        r = peer(domain, secure_env(keystore, ROS_SECURITY_ENCLAVE_OVERRIDE="/teleop"),
                 "--cmd-vel", "0.3", "--traces", "0.5", "--seconds", "2")
    assert r["refused"] == [t for t in COMMAND_TOPICS if t != "rt/cmd_vel"], r
    assert r["matched"], r
    assert r["base_x_last"] - r["base_x_first"] > 0.2, r
    assert r["status"]["cmd_vel_received"] > 0 and r["status"]["received"] == 0, r


def _missing(ks: Path, foreign: Path) -> str:
    (ks / NODE_ENCLAVE / "permissions.p7s").unlink()
    return "permissions.p7s: missing"


def _expired(ks: Path, foreign: Path) -> str:
    shutil.rmtree(ks / NODE_ENCLAVE)  # re-made by keystore.sh, same CA, a certificate already expired
    make_keystore(ks, KEYSTORE_CERT_DAYS="-1")
    return "cert.pem: expired on"


def _tampered(ks: Path, foreign: Path) -> str:
    gov = ks / NODE_ENCLAVE / "governance.p7s"
    text = gov.read_text().replace("<allow_unauthenticated_participants>false", "<allow_unauthenticated_participants>true")
    gov.unlink()  # a symlink to the shared document: replace it, leave the others intact
    gov.write_text(text)
    return "governance.p7s: signature does not match the content"


def _wrong_ca_certificate(ks: Path, foreign: Path) -> str:
    for name in ("cert.pem", "key.pem"):  # a matching pair from another CA
        shutil.copy(foreign / NODE_ENCLAVE / name, ks / NODE_ENCLAVE / name)
    return "cert.pem: not signed by the identity CA"


def _wrong_ca_permissions(ks: Path, foreign: Path) -> str:
    shutil.copy(foreign / NODE_ENCLAVE / "permissions.p7s", ks / NODE_ENCLAVE / "permissions.p7s")
    return "permissions.p7s: not signed by the permissions CA"


@pytest.mark.parametrize("breakage", [_missing, _expired, _tampered, _wrong_ca_certificate, _wrong_ca_permissions],
                         ids=lambda f: f.__name__.strip("_"))
def test_a_broken_security_file_stops_the_node_naming_file_and_reason(build_dir, keystore, foreign_keystore,
                                                                      tmp_path, breakage):
    ks = tmp_path / "keystore"
    shutil.copytree(keystore, ks, symlinks=True)
    expected = breakage(ks, foreign_keystore)
    with secure_node(build_dir, fresh_domain(), ks) as proc:
        code = proc.wait(timeout=20)
        out = proc.stdout.read()
    assert code != 0, out
    assert expected in out, out
    assert str(ks / NODE_ENCLAVE) in out, out  # the full path of the file


def test_permissive_without_keystore_runs_unsecured_and_warns(build_dir, tmp_path):
    domain = fresh_domain()
    with secure_node(build_dir, domain, tmp_path / "no-keystore", strategy="Permissive") as node:
        probe = graph_probe(build_dir, domain, seconds=2)
        r = peer(domain, secure_env(None), "--cmd-vel", "0.3", "--seconds", "2")
        seen = report(probe)
        node.terminate()
        out = node.communicate(timeout=10)[0]
    assert "running WITHOUT DDS Security" in out and "warn" in out, out
    assert r["matched"] and r["base_x_last"] - r["base_x_first"] > 0.2, r
    assert "rt/joint_states" in seen["writers"] and "rt/cmd_vel" in seen["readers"], seen  # the probe works


def test_enforce_without_keystore_refuses_to_start(build_dir, tmp_path):
    with secure_node(build_dir, fresh_domain(), tmp_path / "no-keystore") as proc:
        code = proc.wait(timeout=20)
        out = proc.stdout.read()
    assert code != 0 and "keystore directory missing" in out, out


def test_client_resolves_the_same_variables(monkeypatch, keystore, tmp_path, capsys):
    from openral_client import sros2_qos

    monkeypatch.setenv("ROS_SECURITY_ENABLE", "true")
    monkeypatch.setenv("ROS_SECURITY_STRATEGY", "Enforce")
    monkeypatch.setenv("ROS_SECURITY_KEYSTORE", str(keystore))
    monkeypatch.setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/teleop")
    props = {p.key: p.value for p in sros2_qos.participant_qos("/policy")}  # the override wins
    assert props["dds.sec.auth.identity_certificate"] == f"file:{keystore.resolve()}/enclaves/teleop/cert.pem"
    for key in ("dds.sec.auth.library.path", "dds.sec.access.library.path", "dds.sec.crypto.library.path"):
        assert Path(props[key]).is_file(), props[key]

    monkeypatch.setenv("ROS_SECURITY_KEYSTORE", str(tmp_path))
    with pytest.raises(sros2_qos.SecurityConfigError, match="enclaves/teleop/identity_ca.cert.pem: missing"):
        sros2_qos.participant_qos("/policy")
    monkeypatch.setenv("ROS_SECURITY_STRATEGY", "Permissive")
    assert sros2_qos.participant_qos("/policy") is None
    assert "running WITHOUT DDS Security" in capsys.readouterr().err
    monkeypatch.setenv("ROS_SECURITY_ENABLE", "True")  # not "true": refused, not read as off
    with pytest.raises(sros2_qos.SecurityConfigError, match="ROS_SECURITY_ENABLE"):
        sros2_qos.participant_qos("/policy")


LINK_PEER = """
import json, sys, time
import numpy as np, openral_hal
link = openral_hal.PolicyLink(int(sys.argv[1]), robot_yaml=sys.argv[2], layout="robosuite_panda_omron",
                              check_constants=False)
matched = link.wait_matched(8.0)
first = link.wait_status("any", 0, 8.0)
sent, error = 0, ""
a = np.zeros(12); a[7], a[11] = 0.3, -1.0  # base forward 0.3 m/s
end = time.monotonic() + 2.0
while time.monotonic() < end and first is not None:
    sent += 1
    try:
        link.send(a, first.last_applied_trace_id + sent)
    except ValueError as e:
        error = str(e)
        break
    time.sleep(0.05)
s = link.wait_status("any", 0, 1.0)
tick = link.wait_tick(s.sim_time_ns, 1.0) if s is not None else None
print(json.dumps({"refused": sorted(link.refused), "matched": matched, "status": s is not None,
                  "applied": s.applied if s else 0, "error": error,
                  "base_x": float(tick.position[0]) if tick else None}))
"""


def link_peer(domain: int, env: dict) -> dict:
    done = subprocess.run([sys.executable, "-c", LINK_PEER, str(domain), str(REPO / "config" / "panda_mobile" / "robot.yaml")],
                          env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_policy_link_commands_the_secured_node_as_policy_and_is_refused_as_observer(build_dir, keystore):
    """openral_hal.PolicyLink's participant reads ROS_SECURITY_* as the node does, enclave /policy."""
    domain = fresh_domain()
    with secure_node(build_dir, domain, keystore):
        policy = link_peer(domain, secure_env(keystore))
        observer = link_peer(domain, secure_env(keystore, ROS_SECURITY_ENCLAVE_OVERRIDE="/observer"))
    assert policy["refused"] == [] and policy["matched"] and policy["status"], policy
    assert policy["applied"] > 0 and policy["base_x"] > 0.2, policy  # 0.3 m/s for ~2 s
    chunks = ["rt/openral/safe_action/body_twist", "rt/openral/safe_action/cartesian_delta",
              "rt/openral/safe_action/gripper_position"]
    assert all(t in observer["refused"] for t in chunks), observer
    assert observer["status"] and "refused" in observer["error"], observer  # reads, cannot command
