"""The Gymnasium ids of the package: openral/PandaMobilePickKettle-v0 builds an OpenRalEnv
(gymnasium.make) or an OpenRalVectorEnv (gymnasium.make_vec, its vector entry point), each with
its own lockstep MuJoCo node(s); the task, cameras and base response are keyword arguments:

  gymnasium.make("openral/PandaMobilePickKettle-v0", cameras=(), base_response="robosuite")
  gymnasium.make_vec("openral/PandaMobilePickKettle-v0", num_envs=4, task="pick_kettle")

Registered when openral_client is imported (or through gymnasium's "openral_client:<id>" form).
"""

from __future__ import annotations

PICK_KETTLE = "openral/PandaMobilePickKettle-v0"


def register_envs() -> None:
    import gymnasium

    if PICK_KETTLE in gymnasium.registry:
        return
    gymnasium.register(id=PICK_KETTLE, entry_point="openral_client.env:OpenRalEnv",
                       vector_entry_point="openral_client.vector_env:OpenRalVectorEnv",
                       kwargs={"task": "pick_kettle"})
