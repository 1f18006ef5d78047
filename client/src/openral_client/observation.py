"""What the node publishes for one tick, as robosuite 1.5 PandaOmron's observation dict.

Pure functions of the samples (numpy only), so the mapping is tested without a node. The
conventions follow robosuite's own source (robots/robot.py, robots/mobile_robot.py) and
RoboCasa's object observables:

  robot0_joint_pos / _cos / _sin / _vel  the 7 arm joints (panda_joint1..7) [rad], [rad/s]
  robot0_eef_pos        the grasp site (grip_site, between the pads) in the world frame [m]
  robot0_eef_quat       the hand's orientation in the world frame, (x, y, z, w) as robosuite's
                        convert_quat(..., to="xyzw"); the site has the hand body's orientation,
                        so this is robosuite's body-queried eef_quat and eef_quat_site at once
  robot0_gripper_qpos   robosuite's two finger joints: finger 1 in [0, 0.04], finger 2 in
                        [-0.04, 0] (mirrored), each half the node's panda_gripper opening [m]
  robot0_gripper_qvel   their velocities, the same way [m/s]
  robot0_base_pos       the base centre in the world frame [m] (base_link, on the floor: z = 0)
  robot0_base_quat      the base orientation (yaw only), (x, y, z, w)
  robot0_base_to_eef_pos / _quat   the EE pose in the base frame (robosuite's mobile-robot keys)
  obj_pos, obj_quat     the kettle in the world frame (RoboCasa names its task object "obj")
  obj_to_robot0_eef_pos / _quat    the kettle's pose in the EE frame (RoboCasa's relative keys)
  <camera>_image        H x W x 3 uint8, rgb, row 0 at the top (robosuite's images are flipped
                        upside down unless macros.IMAGE_CONVENTION = "opencv"; this is that
                        "opencv" convention, as ROS images are)
"""

from __future__ import annotations

import math

import numpy as np
import openral_joints  # idl/joints.json: the wire's joints, in wire order

_BASE, _ARM = openral_joints.BASE_SLICE, openral_joints.ARM_SLICE  # x, y, yaw; panda_joint1..7
_GRIPPER = openral_joints.GRIPPER_SLICE.start  # the finger opening, one value


def quat_to_mat(q) -> np.ndarray:
    """(x, y, z, w) -> 3x3 rotation matrix."""
    x, y, z, w = (float(v) for v in q)
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n if n > 0 else 0.0
    return np.array([
        [1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)],
        [s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)],
        [s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)],
    ])


def mat_to_quat(m) -> np.ndarray:
    """3x3 rotation matrix -> (x, y, z, w), w >= 0."""
    m = np.asarray(m, dtype=float)
    t = np.trace(m)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def yaw_quat(yaw: float) -> np.ndarray:
    return np.array([0.0, 0.0, np.sin(yaw / 2.0), np.cos(yaw / 2.0)])


def pose_in(frame_pos, frame_quat, pos, quat) -> tuple[np.ndarray, np.ndarray]:
    """The pose (pos, quat) given in the world frame, expressed in the frame (frame_pos, frame_quat):
    R_f^T (p - p_f) and conj(q_f) q_f, as (x, y, z, w) with w >= 0. Float arithmetic, not numpy:
    on 3-vectors numpy's per-call cost is most of the observation's time."""
    fx, fy, fz, fw = _unit(frame_quat)
    x, y, z, w = _unit(quat)
    dx, dy, dz = (float(pos[0]) - float(frame_pos[0]), float(pos[1]) - float(frame_pos[1]),
                  float(pos[2]) - float(frame_pos[2]))
    # R_f^T d, R_f from the unit quaternion (the rows of R_f^T are the columns of R_f).
    r00, r01, r02 = 1 - 2 * (fy * fy + fz * fz), 2 * (fx * fy - fz * fw), 2 * (fx * fz + fy * fw)
    r10, r11, r12 = 2 * (fx * fy + fz * fw), 1 - 2 * (fx * fx + fz * fz), 2 * (fy * fz - fx * fw)
    r20, r21, r22 = 2 * (fx * fz - fy * fw), 2 * (fy * fz + fx * fw), 1 - 2 * (fx * fx + fy * fy)
    rel = np.array([r00 * dx + r10 * dy + r20 * dz, r01 * dx + r11 * dy + r21 * dz, r02 * dx + r12 * dy + r22 * dz])
    # conj(q_f) * q
    qx = fw * x - fx * w - fy * z + fz * y
    qy = fw * y + fx * z - fy * w - fz * x
    qz = fw * z - fx * y + fy * x - fz * w
    qw = fw * w + fx * x + fy * y + fz * z
    s = -1.0 if qw < 0 else 1.0
    n = s / math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    return rel, np.array([qx * n, qy * n, qz * n, qw * n])


def _unit(q) -> tuple[float, float, float, float]:
    x, y, z, w = (float(v) for v in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    return (x / n, y / n, z / n, w / n) if n > 0 else (0.0, 0.0, 0.0, 1.0)


def _pose(msg) -> tuple[np.ndarray, np.ndarray]:
    p, q = msg.pose.position, msg.pose.orientation
    return np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w])


def image_array(msg) -> np.ndarray:
    """A sensor_msgs/Image as an array of its own (the sample's buffer is not kept): rgb8 ->
    H x W x 3 uint8, 32FC1 -> H x W float32 [m]. Rows may be padded to `step` bytes."""
    if msg.encoding == "rgb8":
        dtype, channels = np.dtype(np.uint8), 3
    elif msg.encoding == "32FC1":
        dtype, channels = np.dtype(">f4" if msg.is_bigendian else "<f4"), 1
    else:
        raise ValueError(f"image encoding {msg.encoding!r}: only rgb8 and 32FC1 are read")
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    rows = np.frombuffer(bytes(msg.data), dtype=np.uint8).reshape(h, step)[:, : w * channels * dtype.itemsize]
    img = rows.copy().view(dtype)
    return img.reshape(h, w, 3) if channels == 3 else img


def observation(joint_state, ee_pose, object_pose=None, images: dict | None = None) -> dict[str, np.ndarray]:
    """One tick's samples (sensor_msgs/JointState, geometry_msgs/PoseStamped, the optional object
    PoseStamped, {camera name: sensor_msgs/Image}) -> the robosuite-keyed observation."""
    names = list(joint_state.name)
    pos = dict(zip(names, joint_state.position))
    vel = dict(zip(names, joint_state.velocity)) if len(joint_state.velocity) == len(names) else {}
    position = np.array([pos[j] for j in openral_joints.NAMES], dtype=np.float64)
    velocity = np.array([vel.get(j, 0.0) for j in openral_joints.NAMES], dtype=np.float64)
    ee = np.concatenate(_pose(ee_pose))
    obj = None if object_pose is None else np.concatenate(_pose(object_pose))
    imgs = {name: msg if isinstance(msg, np.ndarray) else image_array(msg) for name, msg in (images or {}).items()}
    return state_observation(position, velocity, ee, obj, imgs)


def state_observation(position, velocity, ee, obj=None, images: dict | None = None) -> dict[str, np.ndarray]:
    """The same from arrays in the robot description's wire order (openral_hal.TickState):
    `position`, `velocity` (11: base_x, base_y, base_yaw, panda_joint1..7, panda_gripper), `ee`
    and `obj` (x, y, z, qx, qy, qz, qw), {camera: H x W x 3 uint8}."""
    arm = np.asarray(position[_ARM], dtype=np.float64)
    arm_vel = np.asarray(velocity[_ARM], dtype=np.float64)
    opening, opening_vel = float(position[_GRIPPER]), float(velocity[_GRIPPER])
    x, y, yaw = (float(v) for v in position[_BASE])
    eef_pos, eef_quat = np.asarray(ee[:3], dtype=np.float64), np.asarray(ee[3:7], dtype=np.float64)
    base_pos, base_quat = np.array([x, y, 0.0]), yaw_quat(yaw)
    base_to_eef_pos, base_to_eef_quat = pose_in(base_pos, base_quat, eef_pos, eef_quat)
    obs = {
        "robot0_joint_pos": arm,
        "robot0_joint_pos_cos": np.cos(arm),
        "robot0_joint_pos_sin": np.sin(arm),
        "robot0_joint_vel": arm_vel,
        "robot0_eef_pos": eef_pos,
        "robot0_eef_quat": eef_quat,
        "robot0_gripper_qpos": np.array([opening / 2.0, -opening / 2.0]),
        "robot0_gripper_qvel": np.array([opening_vel / 2.0, -opening_vel / 2.0]),
        "robot0_base_pos": base_pos,
        "robot0_base_quat": base_quat,
        "robot0_base_to_eef_pos": base_to_eef_pos,
        "robot0_base_to_eef_quat": base_to_eef_quat,
    }
    if obj is not None:
        obj_pos, obj_quat = np.asarray(obj[:3], dtype=np.float64), np.asarray(obj[3:7], dtype=np.float64)
        rel_pos, rel_quat = pose_in(eef_pos, eef_quat, obj_pos, obj_quat)
        obs.update({"obj_pos": obj_pos, "obj_quat": obj_quat,
                    "obj_to_robot0_eef_pos": rel_pos, "obj_to_robot0_eef_quat": rel_quat})
    for name, img in (images or {}).items():
        obs[f"{name}_image"] = img
    return obs


VECTOR_KEYS = {  # key -> length, for the observation space
    "robot0_joint_pos": 7, "robot0_joint_pos_cos": 7, "robot0_joint_pos_sin": 7, "robot0_joint_vel": 7,
    "robot0_eef_pos": 3, "robot0_eef_quat": 4, "robot0_gripper_qpos": 2, "robot0_gripper_qvel": 2,
    "robot0_base_pos": 3, "robot0_base_quat": 4, "robot0_base_to_eef_pos": 3, "robot0_base_to_eef_quat": 4,
}
OBJECT_KEYS = {"obj_pos": 3, "obj_quat": 4, "obj_to_robot0_eef_pos": 3, "obj_to_robot0_eef_quat": 4}
