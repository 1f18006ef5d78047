# panda_mobile: Franka Panda + Franka Hand on a planar (x, y, yaw) base.
# Joint limits: Franka datasheet (see shared reference); base limits are this project's choice.
name: panda_mobile
model: ../../sim_backend/models/panda_mobile.xml   # relative to this file

# Wire order of JointState and of the 11-wide JOINT_POSITION row. Units: m, rad, m/s, rad/s, N·m, N.
# Every key is required; velocity and effort > 0 (base efforts = the MJCF's actuator forceranges).
# Both backends hold these: targets are rate-limited to `velocity` and kept inside [lower, upper]
# (arm joints with a 0.02 rad margin); with MuJoCo, [lower, upper] must lie inside the MJCF range.
joints:
  - {name: base_x,        lower: -10.0,   upper: 10.0,   velocity: 1.0,   effort: 1500}
  - {name: base_y,        lower: -10.0,   upper: 10.0,   velocity: 1.0,   effort: 1500}
  - {name: base_yaw,      lower: -31.4,   upper: 31.4,   velocity: 1.5,   effort: 500}
  - {name: panda_joint1,  lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
  - {name: panda_joint2,  lower: -1.7628, upper: 1.7628, velocity: 2.175, effort: 87}
  - {name: panda_joint3,  lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
  - {name: panda_joint4,  lower: -3.0718, upper: -0.0698, velocity: 2.175, effort: 87}
  - {name: panda_joint5,  lower: -2.8973, upper: 2.8973, velocity: 2.61,  effort: 12}
  - {name: panda_joint6,  lower: -0.0175, upper: 3.7525, velocity: 2.61,  effort: 12}
  - {name: panda_joint7,  lower: -2.8973, upper: 2.8973, velocity: 2.61,  effort: 12}
  - {name: panda_gripper, lower: 0.0,     upper: 0.08,   velocity: 0.2,   effort: 70}

frames: [base_link, panda_link0, world]   # [] = only the default frame "" is accepted
# The frames each surface is executed in ("" = that default). The arm mount panda_link0 only
# translates from base_link, so an OSC delta means the same in both; "world" is refused there.
command_frames:
  body_twist: [base_link]
  cartesian_delta: [panda_link0, base_link]
end_effectors: [panda_hand]

# Cameras the MuJoCo backend can render (node.yaml selects which): robosuite PandaOmron's names.
# camera = the MJCF camera; rate_hz = the tick rate divided by a whole number; depth adds
# camera/<name>/depth/image_raw (32FC1, metres).
cameras:
  - {name: robot0_eye_in_hand,     camera: robot0_eye_in_hand,     width: 128, height: 128, rate_hz: 20}
  - {name: robot0_agentview_left,  camera: robot0_agentview_left,  width: 128, height: 128, rate_hz: 20}
  - {name: robot0_agentview_right, camera: robot0_agentview_right, width: 128, height: 128, rate_hz: 20}

command_limits:
  max_linear_speed: 1.0      # |vx|, |vy| [m/s]
  max_angular_speed: 1.5     # |wz| [rad/s]
  max_cartesian_delta: 1.0   # normalized OSC_POSE input

controller:                  # robosuite 1.5 OSC_POSE defaults
  kp: 150.0
  damping_ratio: 1.0
  kp_null: 10.0
  output_max: [0.05, 0.05, 0.05, 0.5, 0.5, 0.5]
  joint_kp: 100.0
  joint_damping_ratio: 1.0
  base_kp: 2.0

default_layout: adr_panda_mobile
layouts:
  # ADR-0028c: 0-2 base (vx, vy, wz), 3-8 arm OSC delta, 9 gripper opening [m].
  adr_panda_mobile:
    size: 10
    slices:
      - {name: base,    source: body_twist,      start: 0, fields: [vx, vy, wz]}
      - {name: arm,     source: cartesian_delta, start: 3, fields: [dx, dy, dz, ax, ay, az]}
      - {name: gripper, source: gripper,         start: 9, fields: [opening], default: [0.08]}
  # robosuite 1.5 PandaOmron, HYBRID_MOBILE_BASE composite: every slot in [-1, 1].
  robosuite_panda_omron:
    size: 12
    slices:
      - {name: arm,     source: cartesian_delta, start: 0, fields: [dx, dy, dz, ax, ay, az]}
      - {name: torso,   source: constant,        start: 6, default: [0.0]}
      - {name: base,    source: body_twist,      start: 7, fields: [vx, vy, wz],
         scale: [1.0, 1.0, 0.6666666666666666]}            # 1 m/s, 1 m/s, 1.5 rad/s -> 1
      - {name: gripper, source: gripper,         start: 10, fields: [opening],
         scale: [-25.0], offset: [1.0], default: [-1.0]}   # 0 m -> +1 closed, 0.08 m -> -1 open
      - {name: mode,    source: constant,        start: 11, default: [-1.0]}

# Episode reset (docs/episodes.md): a request with a seed draws each value uniformly from its
# [lo, hi], in a fixed order (base, arm, object), the same on every platform. The ranges lie
# around the home keyframe: base at the origin, arm in Franka's ready pose ±0.1 rad, the kettle
# on the table in front of it. A request may instead carry its initial state; then nothing is
# drawn, and only the joint limits above apply. Without this section only such requests work.
reset:
  base:                      # [m], [m], [rad]
    base_x: [-0.05, 0.05]
    base_y: [-0.05, 0.05]
    base_yaw: [-0.1, 0.1]
  arm:                       # [rad]
    panda_joint1: [-0.1, 0.1]
    panda_joint2: [-0.885398163, -0.685398163]
    panda_joint3: [-0.1, 0.1]
    panda_joint4: [-2.45619449, -2.25619449]
    panda_joint5: [-0.1, 0.1]
    panda_joint6: [1.470796327, 1.670796327]
    panda_joint7: [0.685398163, 0.885398163]
  object:                    # the kettle, upright on the table top: x, y [m], yaw [rad] drawn
    x: [0.92, 0.98]
    y: [-0.05, 0.05]
    yaw: [-0.3, 0.3]
    z: 0.60                  # [m] its resting height (held, not drawn)
