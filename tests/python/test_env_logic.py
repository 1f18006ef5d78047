"""The env's pure logic without a node: observation mapping (robosuite conventions), the task
check of a task file, the Wilson interval of openral-eval."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from builtin_interfaces.msg.dds_ import Time_
from geometry_msgs.msg.dds_ import Point_, Pose_, PoseStamped_, Quaternion_
from openral_client.eval import load_policy, wilson_interval
from openral_client.observation import OBJECT_KEYS, VECTOR_KEYS, image_array, mat_to_quat, observation, quat_to_mat
from openral_client.tasks import Task
from sensor_msgs.msg.dds_ import JointState_
from std_msgs.msg.dds_ import Header_

JOINTS = ["base_x", "base_y", "base_yaw", *[f"panda_joint{i}" for i in range(1, 8)], "panda_gripper"]


def _header() -> Header_:
    return Header_(stamp=Time_(sec=1, nanosec=0), frame_id="world")


def _pose(p, q) -> PoseStamped_:
    return PoseStamped_(header=_header(), pose=Pose_(position=Point_(x=p[0], y=p[1], z=p[2]),
                                                     orientation=Quaternion_(x=q[0], y=q[1], z=q[2], w=q[3])))


def _joint_state(position, velocity) -> JointState_:
    return JointState_(header=_header(), name=JOINTS, position=list(position), velocity=list(velocity),
                       effort=[0.0] * 11)


def _random_quat(rng) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return q if q[3] >= 0 else -q


def test_observation_has_robosuites_keys_shapes_and_conventions():
    rng = np.random.default_rng(0)
    arm = rng.uniform(-1, 1, 7)
    yaw = 0.7
    position = [1.5, -0.4, yaw, *arm, 0.06]
    velocity = [0.1, 0.2, 0.3, *range(7), 0.02]
    ee_p, ee_q = np.array([1.9, -0.2, 0.9]), _random_quat(rng)
    obj_p, obj_q = np.array([2.1, -0.1, 0.65]), _random_quat(rng)
    obs = observation(_joint_state(position, velocity), _pose(ee_p, ee_q), _pose(obj_p, obj_q))

    assert set(obs) == set(VECTOR_KEYS) | set(OBJECT_KEYS)
    for k, n in {**VECTOR_KEYS, **OBJECT_KEYS}.items():
        assert obs[k].shape == (n,) and obs[k].dtype == np.float64, k
    np.testing.assert_array_equal(obs["robot0_joint_pos"], arm)
    np.testing.assert_allclose(obs["robot0_joint_pos_cos"], np.cos(arm))
    np.testing.assert_allclose(obs["robot0_joint_pos_sin"], np.sin(arm))
    np.testing.assert_array_equal(obs["robot0_joint_vel"], np.arange(7.0))
    # robosuite's Panda gripper: finger_joint1 in [0, 0.04], finger_joint2 in [-0.04, 0].
    np.testing.assert_allclose(obs["robot0_gripper_qpos"], [0.03, -0.03])
    np.testing.assert_allclose(obs["robot0_gripper_qvel"], [0.01, -0.01])
    # Quaternions are (x, y, z, w), robosuite's order: the base's yaw is about z.
    np.testing.assert_allclose(obs["robot0_base_quat"], [0, 0, math.sin(yaw / 2), math.cos(yaw / 2)])
    np.testing.assert_allclose(obs["robot0_base_pos"], [1.5, -0.4, 0.0])
    np.testing.assert_array_equal(obs["robot0_eef_quat"], ee_q)
    np.testing.assert_array_equal(obs["obj_pos"], obj_p)
    # Relative poses put the object back where it is when composed with the EE pose...
    r_ee = quat_to_mat(ee_q)
    np.testing.assert_allclose(r_ee @ obs["obj_to_robot0_eef_pos"] + ee_p, obj_p, atol=1e-12)
    np.testing.assert_allclose(r_ee @ quat_to_mat(obs["obj_to_robot0_eef_quat"]), quat_to_mat(obj_q), atol=1e-12)
    # ...and the EE in the base frame is the world offset turned by -yaw.
    c, s = math.cos(yaw), math.sin(yaw)
    d = ee_p - [1.5, -0.4, 0.0]
    np.testing.assert_allclose(obs["robot0_base_to_eef_pos"], [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]],
                               atol=1e-12)


def test_observation_without_object_and_joint_order_read_by_name():
    position = [0.0, 0.0, 0.0, *np.arange(1, 8) / 10, 0.08]
    js = _joint_state(position, [0.0] * 11)
    # The same joints in another order: read by name, not by place.
    perm = list(reversed(range(11)))
    js2 = JointState_(header=_header(), name=[JOINTS[i] for i in perm], position=[position[i] for i in perm],
                      velocity=[0.0] * 11, effort=[0.0] * 11)
    ee = _pose([0.4, 0, 0.9], [1, 0, 0, 0])
    a, b = observation(js, ee), observation(js2, ee)
    assert not set(OBJECT_KEYS) & set(a)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    np.testing.assert_allclose(a["robot0_joint_pos"], np.arange(1, 8) / 10)


def test_quaternion_round_trip():
    rng = np.random.default_rng(1)
    for _ in range(200):
        q = _random_quat(rng)
        np.testing.assert_allclose(mat_to_quat(quat_to_mat(q)), q, atol=1e-12)


def test_image_rows_with_padding():
    # A sensor_msgs/Image's fields (image_array reads only these; the type itself comes with the
    # camera build).
    h, w, step = 3, 4, 16  # 4 bytes of padding per row
    rows = [bytes(range(r * 16, r * 16 + 12)) + b"\xff" * 4 for r in range(h)]
    msg = SimpleNamespace(height=h, width=w, encoding="rgb8", step=step, data=list(b"".join(rows)))
    img = image_array(msg)
    assert img.shape == (3, 4, 3) and img.dtype == np.uint8
    assert img[1, 0].tolist() == [16, 17, 18] and img[2, 3].tolist() == [41, 42, 43]
    with pytest.raises(ValueError, match="rgb8"):
        image_array(SimpleNamespace(height=1, width=1, encoding="bgr8", step=3, data=[0, 0, 0]))


def _obs(z: float) -> dict:
    return {"obj_pos": np.array([1.0, 0.0, z])}


def test_task_check_needs_the_lift_held_for_hold_steps():
    task = Task.load("pick_kettle")
    assert task.hold_steps == 20 and task.max_episode_steps == 500
    check = task.checker()
    check.update(_obs(0.60))
    for _ in range(19):
        check.update(_obs(0.71))
    assert not check.terminated  # 19 steps at +11 cm: not yet held
    check.update(_obs(0.69))     # dips below +10 cm: the count restarts
    for _ in range(19):
        check.update(_obs(0.705))
    assert not check.success
    check.update(_obs(0.705))
    assert check.success and check.terminated and not check.failure and not check.truncated
    assert check.best["obj_pos[2]"] == pytest.approx(0.11)


def test_task_check_failure_and_truncation(tmp_path):
    check = Task.load("pick_kettle").checker()
    check.update(_obs(0.60))
    check.update(_obs(0.35))  # fell 25 cm: off the table
    assert check.failure and check.terminated and not check.success
    f = tmp_path / "short.yaml"
    f.write_text("name: short\nmax_episode_steps: 3\nsuccess:\n  all:\n"
                 "    - {key: obj_pos, index: 2, op: '>=', value: 1.0}\n")
    check = Task.load(f).checker()
    for z in (0.6, 0.6, 0.6):
        check.update(_obs(z))
    assert not check.truncated  # two steps after the initial observation
    check.update(_obs(0.6))
    assert check.truncated and not check.terminated
    f.write_text("success:\n  all:\n    - {key: obj_pos, op: '~', value: 1}\n")
    with pytest.raises(ValueError, match="op"):
        Task.load(f)


def test_wilson_interval():
    # Reference values (Wilson 1927; e.g. statsmodels proportion_confint(method="wilson")).
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.4901624, abs=1e-6) and hi == pytest.approx(0.9433178, abs=1e-6)
    lo, hi = wilson_interval(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.1611252, abs=1e-6)
    lo, hi = wilson_interval(20, 20)
    assert hi == 1.0 and lo == pytest.approx(0.8388748, abs=1e-6)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_load_policy_function_or_class(tmp_path):
    f = tmp_path / "mine.py"
    f.write_text("def act(obs):\n    return [0.5] * 12\n")
    assert load_policy(f"{f}:act")({}) == [0.5] * 12
    assert load_policy("openral_client.policies:zero")({})[11] == -1.0
    pick = load_policy("openral_client.policies:ScriptedPick")
    assert pick.phase == "DRIVE" and hasattr(pick, "reset")
    with pytest.raises(SystemExit):
        load_policy("openral_client.policies")


def test_dropped_by_reason_names_only_the_reasons_that_dropped():
    from openral_client.env import DROP_REASONS, dropped_by_reason

    counts = np.zeros(len(DROP_REASONS), dtype=np.uint64)
    counts[13], counts[2] = 5, 1
    assert dropped_by_reason(SimpleNamespace(dropped=counts)) == {DROP_REASONS[2]: 1, DROP_REASONS[13]: 5}
    assert dropped_by_reason(SimpleNamespace(dropped=np.zeros(len(DROP_REASONS)))) == {}
    assert DROP_REASONS[13] == "SUPERSEDED"  # the names are the node's (fleet_bench reads index 13)
