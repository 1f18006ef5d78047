# The pick task of the demo and of `openral-eval`, as data (openral_client.tasks reads it).
# Conditions compare one component of an observation (OpenRalEnv's robosuite keys) with a value;
# `relative: initial` subtracts that component's value in the episode's first observation.
name: pick_kettle
description: Drive to the table, grasp the kettle by its handle, lift it at least 10 cm and hold it there.
max_episode_steps: 500          # truncated after this many steps (25 s of sim time at 20 Hz)
success:                        # terminated with success once every condition has held for hold_steps steps
  hold_steps: 20                # 1 s at 20 Hz: lifted and held, not tossed
  all:
    - {key: obj_pos, index: 2, op: ">=", value: 0.10, relative: initial}   # kettle 10 cm above where it started
failure:                        # terminated without success as soon as any condition holds
  any:
    - {key: obj_pos, index: 2, op: "<", value: -0.20, relative: initial}   # fell off the table
