"""The slot dispatcher (openral_client.dispatcher) is the exact inverse of the node's packer.

Property, for every layout of robot.yaml: an env action the packer can produce, dispatched into
typed chunks and packed again by the node's own packer (openral_hal.Packer), comes back bit for
bit; any finite action comes back as the nearest action the packer can produce, bit for bit
where it says `exact`. Over the wire: a dispatched trace sent to a real node (twin backend) is
received and applied whole, nothing dropped.
"""

from __future__ import annotations

import math
import struct

import openral_hal as hal
import pytest
from conftest import ROBOT_YAML
from hypothesis import given
from hypothesis import strategies as st
from openral_client.dispatcher import Dispatcher, DispatchError, Layout, load_layouts
from openral_client.process import connected_node, fresh_domain

LAYOUTS, DEFAULT_LAYOUT = load_layouts(ROBOT_YAML)
NAMES = sorted(LAYOUTS)


def bits(values) -> list[int]:
    return [struct.unpack("<Q", struct.pack("<d", float(v)))[0] for v in values]


def command(rows) -> hal.TickCommand:
    """The TickCommand the node's accumulator hands the packer for row 0 of a trace."""
    cmd = hal.TickCommand()
    if rows.cartesian is not None:
        cmd.cartesian.delta = rows.cartesian[0]
    if rows.body_twist is not None:
        cmd.base_twist.twist = rows.body_twist[0]
    if rows.gripper is not None:
        cmd.gripper_commanded = True
        cmd.gripper_opening = rows.gripper[0]
    return cmd


def packer(description, name: str) -> hal.Packer:
    return hal.Packer(description, name)


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
unit = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False, width=64)


@st.composite
def commands(draw):
    """A TickCommand with arbitrary finite components (not only the node's accepted range: the
    inversion is arithmetic, the ranges are the decoder's business)."""
    cmd = hal.TickCommand()
    cmd.cartesian.delta = draw(st.lists(st.one_of(unit, finite), min_size=6, max_size=6))
    cmd.base_twist.twist = draw(st.lists(st.one_of(unit, finite), min_size=6, max_size=6))
    cmd.gripper_commanded = True
    cmd.gripper_opening = draw(st.one_of(st.floats(0.0, 0.08), finite))
    return cmd


def test_the_layouts_read_by_the_client_are_the_nodes(description):
    """openral_client parses robot.yaml's layouts exactly as the node does."""
    assert set(LAYOUTS) == set(description.layouts) and DEFAULT_LAYOUT == description.default_layout
    for name in NAMES:
        assert LAYOUTS[name] == Layout.from_hal(description.layout(name)), name
        assert LAYOUTS[name].defaults == list(description.layout(name).defaults)


@pytest.mark.parametrize("name", NAMES)
@given(cmd=commands())
def test_every_packed_action_comes_back_bit_for_bit(description, name, cmd):
    p = packer(description, name)
    action = p.pack(cmd)
    if not all(math.isfinite(v) for v in action):
        return  # scale * huge overflowed: not an action
    trace = Dispatcher(LAYOUTS[name]).dispatch(action)
    assert trace.exact, (list(action), trace)
    again = p.pack(command(trace))
    assert bits(again) == bits(action), (list(action), list(again))


@pytest.mark.parametrize("name", NAMES)
@given(data=st.data())
def test_any_action_comes_back_as_the_nearest_the_packer_can_produce(description, name, data):
    layout = LAYOUTS[name]
    values = []
    for slot, default in enumerate(layout.defaults):
        constant = any(s.source == "constant" and s.start <= slot < s.start + s.width for s in layout.slices)
        values.append(default if constant else data.draw(st.one_of(unit, finite), label=f"slot {slot}"))
    p = packer(description, name)
    trace = Dispatcher(layout).dispatch(values)
    again = p.pack(command(trace))
    for slot, (want, got) in enumerate(zip(values, again)):
        if trace.exact or slot not in trace.inexact_slots:
            assert bits([got]) == bits([want]), (slot, want, got)
            continue
        # Not reachable: no neighbour of the dispatched component packs nearer.
        s = next(s for s in layout.slices if s.start <= slot < s.start + s.width)
        k = slot - s.start
        rows = {"cartesian_delta": trace.cartesian, "body_twist": trace.body_twist}
        x = trace.gripper[0] if s.source == "gripper" else rows[s.source][0][s.fields[k]]
        for nx in (math.nextafter(x, math.inf), math.nextafter(x, -math.inf)):
            assert abs(s.scale[k] * nx + s.offset[k] - want) >= abs(got - want), (slot, want, got, nx)


@pytest.mark.parametrize("name", NAMES)
@given(horizon=st.integers(1, 8), data=st.data())
def test_a_horizon_of_actions_is_one_trace_with_a_row_per_tick(description, name, horizon, data):
    p = packer(description, name)
    actions = [p.pack(data.draw(commands())) for _ in range(horizon)]
    if not all(math.isfinite(v) for a in actions for v in a):
        return
    trace = Dispatcher(LAYOUTS[name]).dispatch(actions)
    assert trace.exact
    for k, action in enumerate(actions):
        row = type(trace)(cartesian=trace.cartesian and [trace.cartesian[k]],
                          body_twist=trace.body_twist and [trace.body_twist[k]], gripper=trace.gripper and [trace.gripper[k]])
        assert bits(p.pack(command(row))) == bits(action)


def test_the_surfaces_of_a_trace_are_the_layouts_sources():
    d = Dispatcher(LAYOUTS["adr_panda_mobile"])
    trace = d.dispatch([0.1, 0.2, 0.3, 1, 2, 3, 4, 5, 6, 0.04])
    assert trace.body_twist == [[0.1, 0.2, 0.0, 0.0, 0.0, 0.3]]
    assert trace.cartesian == [[1, 2, 3, 4, 5, 6]] and trace.gripper == [0.04] and trace.chunk_count == 3


def test_robosuite_panda_omron_units():
    """PandaOmron's 12-D in [-1, 1]: base normalized by 1 m/s and 1.5 rad/s, gripper +1 = closed."""
    d = Dispatcher.from_robot_yaml(ROBOT_YAML, "robosuite_panda_omron")
    trace = d.dispatch([0.0] * 6 + [0.0, 0.5, -0.5, 1.0, 1.0, -1.0])
    assert trace.body_twist[0][0] == 0.5 and trace.body_twist[0][1] == -0.5
    assert trace.body_twist[0][5] == pytest.approx(1.5)
    assert trace.gripper[0] == 0.0
    assert d.dispatch([0.0] * 6 + [0.0, 0, 0, 0, -1.0, -1.0]).gripper[0] == pytest.approx(0.08)


def test_actions_the_layout_cannot_express_are_refused():
    d = Dispatcher.from_robot_yaml(ROBOT_YAML, "robosuite_panda_omron")
    with pytest.raises(DispatchError, match="12"):
        d.dispatch([0.0] * 10)
    with pytest.raises(DispatchError, match="not finite"):
        d.dispatch([math.nan] + [0.0] * 10 + [-1.0])
    with pytest.raises(DispatchError, match="torso"):
        d.dispatch([0.0] * 6 + [0.3] + [0.0] * 4 + [-1.0])
    lenient = Dispatcher(d.layout, check_constants=False).dispatch([0.0] * 6 + [0.3] + [0.0] * 4 + [1.0])
    assert not lenient.exact and lenient.inexact_slots == [6, 11]
    with pytest.raises(DispatchError, match="1..64"):
        d.dispatch([[0.0] * 11 + [-1.0]] * 65)


@pytest.mark.timeout(60)
def test_a_dispatched_trace_is_applied_by_a_real_node(build_dir):
    """Over the wire, twin backend: every chunk of every dispatched trace received and applied."""
    d = Dispatcher.from_robot_yaml(ROBOT_YAML)
    with connected_node(build_dir, fresh_domain(), "--backend", "twin", "--rate", "50") as (client, _):
        start = client.latest_status().last_applied_trace_id
        sent = 0
        for k in range(1, 11):
            trace = d.dispatch([0.05 * k, 0.0, 0.1, 0.1, 0.0, -0.1, 0.0, 0.0, 0.0, 0.008 * (k % 5)])
            trace.send(client, start + k)
            sent += trace.chunk_count
            client.wait_status(lambda s, t=start + k: s.last_applied_trace_id >= t, timeout=5)
        s = client.wait_status(lambda s: s.applied >= sent)
        assert s.received == sent and s.applied == sent, (s.received, s.applied, sent)
        assert sum(s.dropped) == 0 and s.pending == 0 and s.partial_flushes == 0
        assert s.last_applied_trace_id == start + 10


@pytest.mark.timeout(90)
def test_the_example_in_docs_policy_md_runs(build_dir):
    """docs/policy.md's example, as written, against a real node."""
    import re
    import subprocess
    import sys

    from conftest import REPO, child_env

    page = (REPO / "docs" / "policy.md").read_text()
    example = re.search(r"^```python\n(.*?)^```", page, re.S | re.M).group(1)
    r = subprocess.run([sys.executable, "-c", example], cwd=REPO, capture_output=True, text=True, timeout=80,
                       env=child_env(OPENRAL_BUILD_DIR=str(build_dir), OPENRAL_TEST_DOMAIN=str(fresh_domain())))
    assert r.returncode == 0, r.stdout + r.stderr
    m = re.search(r"base x ([\d.]+) m, gripper (\d+) mm, received (\d+), applied (\d+), dropped (\d+)", r.stdout)
    assert m, r.stdout
    assert float(m[1]) > 0.3 and int(m[2]) < 5 and m[3] == m[4] and m[5] == "0", r.stdout
