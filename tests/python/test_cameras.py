"""Over the wire: the MuJoCo node's cameras. Frames arrive at the configured rate, each stamped
with a joint_states stamp, not blank; CameraInfo's K follows the MJCF fovy; HalStatus counts
frames; in lockstep the frames of a tick are out before the next trace is taken, and two runs
give the same image bytes; no GL is a start-up error."""

from __future__ import annotations

import math
import shutil
import subprocess
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import REPO, child_env
from openral_client.process import connected_node, fresh_domain, node_executable

pytestmark = pytest.mark.timeout(180)

CAMERAS = ("robot0_eye_in_hand", "robot0_agentview_left")
MJCF = REPO / "sim_backend" / "models" / "panda_mobile.xml"


def mjcf_fovy(name: str) -> float:
    cam = next(c for c in ET.parse(MJCF).iter("camera") if c.get("name") == name)
    return float(cam.get("fovy", "45"))


def readers(client, depth=False):
    from openral_client.cameras import CameraReader

    return {n: CameraReader(client.participant, n, depth=depth) for n in CAMERAS}


def test_frames_at_rate_stamped_like_joint_states_with_intrinsics(build_dir):
    from openral_client.cameras import image_array
    from openral_client.digest import stamp_ns

    with connected_node(build_dir, fresh_domain(), "--backend", "mujoco", "--rate", "20",
                        "--cameras", ",".join(CAMERAS)) as (client, _):
        cams = readers(client)
        time.sleep(0.5)  # readers match the image writers
        for c in cams.values():
            c.poll()
            c.frames.images.clear()
        first = client.latest_status().tick
        end = time.monotonic() + 4.0
        while time.monotonic() < end:
            for c in cams.values():
                c.poll()
            time.sleep(0.2)
        status = client.latest_status()
        time.sleep(0.5)  # the last window's frames are still on their way
        for c in cams.values():
            c.poll()
        client.poll()
        js_stamps = {stamp_ns(m) for m in client.received["joint_states"].samples}
    period = status.period_ns
    window = range(first * period, status.tick * period + 1, period)  # the ticks of the window
    ticks = len(window)
    assert ticks >= 60
    assert list(status.camera_names) == list(CAMERAS)
    for i, name in enumerate(CAMERAS):
        frames = cams[name].frames
        in_window = [s for s in frames.images if s in window]
        assert len(in_window) >= 0.95 * ticks, (name, len(in_window), ticks, list(status.frames_skipped))
        assert set(frames.images) <= js_stamps, name  # every frame shows a published tick
        img = image_array(next(iter(frames.images.values())))
        assert img.shape == (128, 128, 3) and img.dtype == np.uint8
        assert img.std() > 10 and len(np.unique(img.reshape(-1, 3), axis=0)) > 32, name  # not blank
        info = frames.info
        assert info is not None and info.distortion_model == "plumb_bob" and list(info.d) == [0.0] * 5
        f = 0.5 * 128 / math.tan(math.radians(mjcf_fovy(name)) / 2)
        assert info.k == pytest.approx([f, 0, 64, 0, f, 64, 0, 0, 1])
        assert info.p == pytest.approx([f, 0, 64, 0, 0, f, 64, 0, 0, 0, 1, 0])
        assert info.header.frame_id == f"{name}_optical_frame"
        assert status.frames_rendered[i] + status.frames_skipped[i] >= status.tick - 1
        assert status.frames_rendered[i] >= 0.95 * status.tick


def test_depth_is_in_metres(build_dir, tmp_path):
    from openral_client.cameras import CameraReader, image_array

    robot = tmp_path / "robot.yaml"
    text = (REPO / "config" / "panda_mobile" / "robot.yaml").read_text()
    text = text.replace("model: ../../sim_backend", f"model: {REPO}/sim_backend")
    robot.write_text(text.replace("camera: robot0_agentview_left,  width: 128, height: 128, rate_hz: 20}",
                                  "camera: robot0_agentview_left,  width: 96, height: 64, rate_hz: 10, depth: true}"))
    node = tmp_path / "node.yaml"
    node.write_text((REPO / "config" / "panda_mobile" / "node.yaml").read_text().replace(
        "robot_description: robot.yaml", f"robot_description: {robot}"))
    with connected_node(build_dir, fresh_domain(), "--config", str(node), "--cameras", "robot0_agentview_left") as (client, _):
        cam = CameraReader(client.participant, "robot0_agentview_left", depth=True)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and not (cam.frames.depth and cam.frames.images):
            cam.poll()
            time.sleep(0.05)
    stamp, msg = next(iter(cam.frames.depth.items()))
    assert msg.encoding == "32FC1" and msg.step == 96 * 4
    d = image_array(msg)
    assert d.shape == (64, 96)
    # The camera is 1.3 m up, 1.2-1.4 m behind the table: the scene lies 0.5 m to a few metres away.
    centre = float(np.median(d[24:40, 40:56]))
    assert 0.5 < centre < 4.0, centre
    assert np.isfinite(d).all() and d.min() > 0
    assert stamp in cam.frames.images  # depth and colour of the same tick


def lockstep_run(build_dir, steps: int):
    """A lockstep episode with fixed actions, each trace sent only once the previous tick's frames
    arrived. @return (image digests by camera, status)."""
    from openral_client.cameras import image_digest

    with connected_node(build_dir, fresh_domain(), "--lockstep", "--lockstep-wait", "0.5", "--backend", "mujoco",
                        "--rate", "20", "--cameras", ",".join(CAMERAS), first_tick=0) as (client, _):
        cams = readers(client)
        period = 50_000_000
        for k in range(steps + 1):
            if k > 0:
                client.send_trace(k, cartesian=[[0.3, 0.0, -0.2, 0, 0, 0]], gripper=[0.08 - 0.004 * k],
                                  body_twist=[[0.1, 0, 0, 0, 0, 0]])
            deadline = time.monotonic() + 10
            while not all(k * period in c.frames.images for c in cams.values()):
                assert time.monotonic() < deadline, f"no frames of tick {k}"
                for c in cams.values():
                    c.poll()
                time.sleep(0.002)
        status = client.wait_status(lambda s: s.tick == steps)
        return {n: image_digest(c.frames.images) for n, c in cams.items()}, status


def test_lockstep_frames_come_before_the_next_tick_and_repeat_bit_for_bit(build_dir):
    a, status = lockstep_run(build_dir, 15)
    b, _ = lockstep_run(build_dir, 15)
    assert a == b
    assert list(status.frames_skipped) == [0, 0]
    # Tick 15's status is written before its frames are: only ticks 0..14 are sure to be counted
    # (the loop above received the frames of every tick 0..15).
    assert all(r >= 15 for r in status.frames_rendered), list(status.frames_rendered)


def test_twin_says_it_renders_no_cameras(build_dir):
    out = subprocess.run([str(node_executable(build_dir)), "--backend", "twin", "--duration", "0.2",
                          "--domain", str(fresh_domain())], env=child_env(), capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "backend twin renders no cameras" in out.stdout + out.stderr


def test_unknown_camera_is_a_configuration_error(build_dir):
    out = subprocess.run([str(node_executable(build_dir)), "--cameras", "robot0_eye_in_hand,nope", "--duration", "0.2",
                          "--domain", str(fresh_domain())], env=child_env(), capture_output=True, text=True, timeout=30)
    assert out.returncode == 2
    assert "'nope' is not a camera of robot 'panda_mobile'" in out.stdout + out.stderr


def no_gl_prefix() -> list[str] | None:
    """A user + mount namespace in which both GL libraries are /dev/null (not loadable)."""
    unshare = shutil.which("unshare")
    libs = [p for p in ("/usr/lib/x86_64-linux-gnu/libEGL.so.1", "/usr/lib/x86_64-linux-gnu/libOSMesa.so.8")]
    if unshare is None or not all(shutil.os.path.exists(p) for p in libs):
        return None
    script = " && ".join(f"mount --bind /dev/null {p}" for p in libs) + ' && exec "$@"'
    probe = subprocess.run([unshare, "-rm", "sh", "-c", script, "sh", "true"], capture_output=True)
    return [unshare, "-rm", "sh", "-c", script, "sh"] if probe.returncode == 0 else None


def test_cameras_without_gl_exit_2_and_none_still_runs(build_dir):
    prefix = no_gl_prefix()
    if prefix is None:
        pytest.skip("needs unshare -rm (user and mount namespaces) to hide the GL libraries")
    exe = str(node_executable(build_dir))
    args = ["--duration", "0.2", "--domain", str(fresh_domain())]
    out = subprocess.run([*prefix, exe, *args], env=child_env(), capture_output=True, text=True, timeout=30)
    assert out.returncode == 2, out.stdout + out.stderr
    log = out.stdout + out.stderr
    assert "no OpenGL context for offscreen rendering" in log and "--cameras none" in log
    ok = subprocess.run([*prefix, exe, *args, "--cameras", "none"], env=child_env(), capture_output=True, text=True,
                        timeout=30)
    assert ok.returncode == 0, ok.stdout + ok.stderr
