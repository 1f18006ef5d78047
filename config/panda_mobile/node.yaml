# HAL node configuration. Times in seconds; they are rounded up to whole ticks.
robot_description: robot.yaml   # relative to this file
backend: mujoco                 # mujoco | twin
layout: ""                      # "" = the description's default_layout
rate_hz: 20                     # tick rate; 1e9 / rate_hz must be a whole number of ns
max_wait: 0.05                  # a partial trace waits at most this long (default one tick)
cmd_vel_timeout: 0.5            # teleop twist expires after this
command_timeout: 1.0            # watchdog: no policy trace this long -> trace retired, arm holds, base stops
max_command_age: 0.5            # chunk stamp older than this -> TOO_OLD (0 = off, e.g. sim time / lockstep)
max_clock_skew: 0.05            # chunk stamp further ahead than this -> FROM_FUTURE (0 = off)
pending_traces: 8               # accumulator capacity (1..16)
command_qos_depth: 256          # samples each command reader holds (KEEP_ALL: a full reader holds the writer back)
status_every_ticks: 1           # publish rt/openral/hal/status every N ticks
node_name: panda_mobile_hal     # the node's name in the ROS 2 graph (ros_discovery_info)
namespace: /                    # ROS 2 namespace: /robot1 puts every topic under rt/robot1/...
allow_hashless_writers: false   # true: command writers announcing no RIHS01 type hash (ROS 2 Humble,
                                # plain DDS tools) are obeyed unchecked -- see docs/ros2.md, "Type identity"
cameras: [robot0_eye_in_hand, robot0_agentview_left]   # rendered (MuJoCo backend); [] = none,
                                # or --cameras a,b|none. Topics: camera/<name>/{image_raw, camera_info}
camera_render:                  # the camera path's own visual quality (docs/cameras.md: the cost of each)
  shadow_size: 0                # shadow map side [px]; 0 = no shadows (MuJoCo's default 4096 costs ~60 ms/frame in software GL)
  multisamples: 0               # offscreen multisampling; 0 = none
  gl: auto                      # auto (EGL, then OSMesa) | egl | osmesa
  scene: robosuite              # robosuite: robosuite 1.5.2's meshes and textures where installed
                                # (scripts/fetch_robosuite_assets.sh), else the model's own; primitive
