"""OpenRalVectorEnv: K lockstep nodes as one gymnasium.vector.VectorEnv, driven from one process.

  import gymnasium as gym, openral_client
  envs = gym.make_vec("openral/PandaMobilePickKettle-v0", num_envs=4, cameras=())
  obs, infos = envs.reset(seed=0)                    # env i: seed 0 + i
  obs, rewards, terminations, truncations, infos = envs.step(envs.action_space.sample())

Each env is an OpenRalEnv with a node of its own (its own DDS domain) and its own
openral_hal.PolicyLink. A step sends every env's trace first, then awaits each env's tick, so
the K nodes step in parallel while the policy's process waits once; the links release the GIL,
so no threads are needed. Observations are the single env's dict with a leading K; infos follow
Gymnasium's vector convention (a value array and a `_key` mask per key).

Autoreset is Gymnasium 1.x's NEXT_STEP: the step after an env terminated or truncated resets it
(its action ignored) and returns its first observation with reward 0 and both flags False. An
env reset with seed None draws from its own generator, which reset(seed=S) seeded with S + i,
so the same seeds give each env the results of a lone OpenRalEnv with that seed.
"""

from __future__ import annotations

from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from openral_client.env import OpenRalEnv
from openral_client.vector_infos import merged


class OpenRalVectorEnv(VectorEnv):
    """K OpenRalEnvs stepped in parallel (see the module doc). `env_kwargs` go to each one."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 2, **env_kwargs) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs={num_envs}: at least 1")
        if env_kwargs.get("lockstep", True) is False:
            raise ValueError("OpenRalVectorEnv steps lockstep nodes (lockstep=False is a lone OpenRalEnv's)")
        env_kwargs.pop("max_episode_steps", None)  # the task file says when an episode ends
        self.num_envs = num_envs
        per_env = [dict(env_kwargs) for _ in range(num_envs)]
        if env_kwargs.get("domain") is not None and "namespace" not in env_kwargs:
            for i, kw in enumerate(per_env):  # one domain: a namespace each, as openral-eval's robots
                kw["namespace"] = f"/env{i + 1}"
        # Each node starts in about a second: start them side by side (the waits release the GIL).
        with ThreadPoolExecutor(max_workers=num_envs) as pool:
            futures = [pool.submit(OpenRalEnv, **kw) for kw in per_env]
            envs, errors = [], []
            for f in futures:
                try:
                    envs.append(f.result())
                except Exception as e:  # noqa: BLE001 (the others are closed, the first error raised)
                    errors.append(e)
        if errors:
            for e in envs:
                e.close()
            raise errors[0]
        self.envs = envs
        first = envs[0]
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.render_mode = first.render_mode
        self._autoreset = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        """Every env's episode reset: seed S gives env i the seed S + i, a list one seed each.
        options["reset_mask"] (a K-long bool array) resets only those envs; every other option
        goes to each env's reset. @return (batched obs, infos)."""
        options = dict(options or {})
        mask = np.asarray(options.pop("reset_mask", np.ones(self.num_envs, dtype=bool)), dtype=bool)
        if seed is None or isinstance(seed, int):
            seeds = [None if seed is None else seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"{len(seeds)} seeds for {self.num_envs} envs")
        for i in np.flatnonzero(mask):
            self.envs[i]._send_reset(seeds[i], options or None)
        results: list = [None] * self.num_envs
        for i in np.flatnonzero(mask):
            results[i] = self.envs[i]._await_reset()
        infos: dict = {}
        for i in np.flatnonzero(mask):
            infos = self._add_info(infos, results[i][1], i)
        self._autoreset[mask] = False
        if not mask.all():  # the others keep their last observation
            for i in np.flatnonzero(~mask):
                results[i] = (self.envs[i]._last_obs, {})
        return self._batch([r[0] for r in results]), infos

    def step(self, actions):
        """One tick of every node at once: all traces sent (or, after an episode ended, the
        reset request), then each tick awaited. @return batched (obs, rewards, terminations,
        truncations, infos)."""
        actions = np.asarray(actions, dtype=np.float64)
        expected = (self.num_envs, *self.single_action_space.shape)
        if actions.shape != expected:
            raise ValueError(f"actions of shape {actions.shape}: expected {expected}")
        actions = np.clip(actions, -1.0, 1.0)  # all K at once
        for i, env in enumerate(self.envs):
            if self._autoreset[i]:
                env._send_reset(None, None)
            else:
                env._send_trace(env._as_sent(actions[i]))
        k = self.num_envs
        rewards = np.zeros(k, dtype=np.float64)
        terminations = np.zeros(k, dtype=bool)
        truncations = np.zeros(k, dtype=bool)
        resets, applied = {}, [None] * k
        for i, env in enumerate(self.envs):
            if self._autoreset[i]:
                resets[i] = env._await_reset()
            else:
                status, tick = env._await_applied()
                applied[i] = (status, env._took(int(status.sim_time_ns), tick))
        if resets:
            rows = [resets[i][0] if i in resets else self.envs[i]._tick_observation(applied[i][1])
                    for i in range(k)]
            obs = self._batch(rows)
        else:
            obs = self._batch_ticks([tick for _, tick in applied])
            rows = [BatchRow(obs, i) for i in range(k)]
        infos = []
        for i, env in enumerate(self.envs):
            if i in resets:
                infos.append(resets[i][1])
                continue
            _, rewards[i], terminations[i], truncations[i], info = env._finish_step(rows[i], applied[i][0])
            infos.append(info)
        self._autoreset = terminations | truncations
        return obs, rewards, terminations, truncations, merged(infos, self._add_info)

    def render(self):
        """Each env's render(), as a tuple (None where an env has no camera)."""
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs) -> None:
        for env in getattr(self, "envs", []):
            env.close()

    def _batch_ticks(self, ticks: list) -> dict:
        """Every env's tick as one batched observation: openral_hal's vectors of all K ticks in
        one call (each row what the env's own observation holds), the images copied in once."""
        import openral_hal

        vectors = openral_hal.batched_observation(ticks)
        images = [dict(zip(env.cameras, env._images(tick))) for env, tick in zip(self.envs, ticks)]
        out = {}
        for key, space in self.single_observation_space.spaces.items():
            if key in vectors:
                out[key] = vectors[key]
                continue
            a = np.empty((self.num_envs, *space.shape), dtype=space.dtype)
            for i, by_camera in enumerate(images):
                a[i] = by_camera[key.removesuffix("_image")]
            out[key] = a
        return out

    def _batch(self, observations: list[dict]) -> dict:
        # Into arrays made once per key and step: np.stack's per-call cost on small vectors was
        # most of a vector step's own time.
        out = {}
        for k, space in self.single_observation_space.spaces.items():
            a = np.empty((self.num_envs, *space.shape), dtype=space.dtype)
            for i, o in enumerate(observations):
                a[i] = o[k]
            out[k] = a
        return out


class BatchRow(Mapping):
    """Env i's observation as a view of the batch: its arrays are made only for the keys read
    (the task's few), not all of them every step."""

    __slots__ = ("_batch", "_i")

    def __init__(self, batch: dict, i: int) -> None:
        self._batch, self._i = batch, i

    def __getitem__(self, key):
        return self._batch[key][self._i]

    def __iter__(self):
        return iter(self._batch)

    def __len__(self) -> int:
        return len(self._batch)
