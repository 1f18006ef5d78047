"""Both backends from Python: one period per step, ADR twin rules, and refusals at the
backend boundary that never poison the simulation."""

import math

import numpy as np
import openral_hal as h
import pytest

PERIOD = 50_000_000


@pytest.fixture(params=["mujoco", "twin"])
def backend(request, description):
    cls = h.MujocoBackend if request.param == "mujoco" else h.DigitalTwin
    return cls(description, "", PERIOD)


@pytest.fixture
def packer(description):
    return h.Packer(description, "")


def test_sim_time_is_exactly_ticks_times_period_whatever_is_commanded(backend, packer):
    rng = np.random.default_rng(3)
    for n in range(1, 31):
        backend.step(packer.pack(cartesian=rng.uniform(-1, 1, 6), body_twist=[0.2, 0, 0, 0, 0, 0.3], gripper=0.02))
        snap = backend.snapshot()
        assert snap.sim_time_ns == n * PERIOD
        assert snap.physics_steps == n


def test_wrong_length_and_nan_actions_raise_and_leave_a_finite_world(backend, packer):
    good = packer.pack(cartesian=[0.1, 0, 0, 0, 0, 0])
    backend.step(good)
    with pytest.raises(ValueError, match="refused"):
        backend.step(np.zeros(7))
    bad = good.copy()
    bad[4] = math.nan
    with pytest.raises(ValueError, match="refused"):
        backend.step(bad)
    with pytest.raises(ValueError, match="at most 64"):
        backend.step(np.zeros(65))
    snap = backend.snapshot()
    assert snap.sim_time_ns == 3 * PERIOD  # refused steps still advance exactly one period
    assert np.all(np.isfinite(snap.position)) and np.all(np.isfinite(snap.ee_position))
    backend.step(good)
    assert backend.snapshot().sim_time_ns == 4 * PERIOD


def test_twin_records_cartesian_delta_without_moving_the_arm(description, packer):
    twin = h.DigitalTwin(description, "", PERIOD)
    before = twin.snapshot().position.copy()
    for _ in range(10):
        twin.step(packer.pack(cartesian=[1, 0, 0, 0, 0, 0.5]))
    snap = twin.snapshot()
    assert np.array_equal(snap.position[3:10], before[3:10])
    assert list(snap.last_cartesian_delta) == [1, 0, 0, 0, 0, 0.5]


def test_mujoco_cartesian_delta_moves_the_end_effector(description, packer):
    sim = h.MujocoBackend(description, "", PERIOD)
    x0 = sim.snapshot().ee_position.copy()
    for _ in range(20):
        sim.step(packer.pack(cartesian=[1, 0, 0, 0, 0, 0]))
    assert sim.snapshot().ee_position[0] - x0[0] > 0.15


def test_scripted_pick_lifts_the_kettle_in_process(description, packer):
    sim = h.MujocoBackend(description, "", PERIOD)
    script = h.ScriptedPick()
    z0 = sim.snapshot().object_position[2]
    for _ in range(600):
        cmd = script.next(sim.snapshot())
        if script.phase in (h.PickPhase.DONE, h.PickPhase.FAILED):
            break
        sim.step(packer.pack(cmd))
    assert script.phase == h.PickPhase.DONE
    assert sim.snapshot().object_position[2] - z0 >= 0.10


def test_reset_starts_an_episode_from_the_drawn_state_and_time_carries_on(backend, packer, description):
    rules = h.EpisodeRules(description)
    for _ in range(5):
        backend.step(packer.pack(body_twist=[0.3, 0, 0, 0, 0, 0.2]))
    base, arm, obj = rules.draw(7)
    assert rules.draw(7) == (base, arm, obj) and rules.draw(8) != (base, arm, obj)
    assert backend.can_reset and backend.reset(base, arm, obj)
    snap = backend.snapshot()
    assert snap.sim_time_ns == 5 * PERIOD
    assert list(snap.position[:3]) == list(base) and list(snap.position[3:10]) == list(arm)
    backend.step(packer.pack())
    assert backend.snapshot().sim_time_ns == 6 * PERIOD
