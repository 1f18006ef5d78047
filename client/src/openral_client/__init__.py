"""openral_client: the policy side of the panda_mobile HAL node, as a library.

  openral_client.process     start / stop a node, fresh test domains, the loopback DDS env (stdlib only)
  openral_client.client      HalClient: typed command writers and output readers over Cyclone DDS
  openral_client.dispatcher  flat env action (a robot.yaml layout) -> the typed chunks of one trace
  openral_client.env         OpenRalEnv: the node as a Gymnasium env (robosuite PandaOmron conventions)
  openral_client.vector_env  OpenRalVectorEnv: K lockstep nodes as one gymnasium.vector.VectorEnv
  openral_client.registration the Gymnasium ids (openral/PandaMobilePickKettle-v0: make, make_vec)
  openral_client.observation one tick's samples -> robosuite-keyed observation dict
  openral_client.tasks       a task's success / failure / time limit as data (YAML)
  openral_client.eval        openral-eval: success rate over N episodes on K parallel nodes
  openral_client.policies    example policies (the scripted pick from observations)
  openral_client.errors      NodeError: the node did not do what was asked in time, or exited
  openral_client.cameras     readers of the node's camera topics
  openral_client.bag         BagRecorder: a ROS 2 bag of what the node published and the policy sent
  openral_client.digest      trajectory_digest: SHA-256 over a joint_states trajectory
  openral_client.sros2_qos   ROS 2 security variables (SROS2) for the client's participant
  openral_client.type_hashes the ROS 2 type hashes (RIHS01) the build computed

This package imports nothing itself but, where it is installed, gymnasium (to register the ids
above), so `openral_client.process` works where cyclonedds is not installed (the ROS 2 test venvs).
"""

__version__ = "0.1.0"

try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # a venv without the env's dependencies: nothing to register
    pass
else:
    from openral_client.registration import register_envs as _register_envs

    _register_envs()
