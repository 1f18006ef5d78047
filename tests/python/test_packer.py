"""Packer from Python: both shipped layouts, and a property test that random valid commands
(decoded through the real decoder first) land in exactly the slots their layout declares."""

from __future__ import annotations

import numpy as np
import openral_hal as hal
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

LAYOUTS = ["adr_panda_mobile", "robosuite_panda_omron"]


def expected_slots(layout, cartesian, twist, gripper):
    """The layout's own definition, evaluated independently of the C++ packer."""
    out = list(layout.defaults)
    for s in layout.slices:
        for k in range(s.width):
            slot = s.start + k
            if s.source == hal.SliceSource.CONSTANT:
                out[slot] = s.defaults[k]
            elif s.source == hal.SliceSource.CARTESIAN_DELTA:
                out[slot] = s.scale[k] * cartesian[s.fields[k]] + s.offset[k]
            elif s.source == hal.SliceSource.BODY_TWIST:
                out[slot] = s.scale[k] * twist[s.fields[k]] + s.offset[k]
            elif s.source == hal.SliceSource.GRIPPER:
                out[slot] = (s.defaults[k] if gripper is None
                             else s.scale[k] * gripper + s.offset[k])
    return np.array(out)


@pytest.fixture(scope="module", params=LAYOUTS)
def layout_name(request):
    return request.param


def test_adr_layout_slots(description):
    p = hal.Packer(description)  # default layout
    assert p.size == 10
    out = p.pack(cartesian=[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], body_twist=[0.7, -0.2, 0, 0, 0, 1.1],
                 gripper=0.03)
    np.testing.assert_array_equal(out, [0.7, -0.2, 1.1, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.03])


def test_adr_layout_empty_command_is_zero_motion_and_open_gripper(description):
    np.testing.assert_array_equal(hal.Packer(description).pack(), [0.0] * 9 + [0.08])


def test_panda_omron_layout_slots(description):
    p = hal.Packer(description, "robosuite_panda_omron")
    assert p.size == 12
    out = p.pack(cartesian=[1, -1, 0.5, 0, 0, -0.5], body_twist=[1.0, -1.0, 0, 0, 0, 1.5], gripper=0.0)
    np.testing.assert_allclose(out, [1, -1, 0.5, 0, 0, -0.5, 0.0, 1.0, -1.0, 1.0, 1.0, -1.0],
                               rtol=0, atol=1e-15)
    # open gripper -> -1 (robosuite: +1 closes); torso 0 and mode flag -1 whatever is commanded
    assert p.pack(gripper=0.08)[10] == pytest.approx(-1.0)
    np.testing.assert_array_equal(p.pack(), [0.0] * 10 + [-1.0, -1.0])


def test_pack_accepts_a_tick_command_and_typed_rows(description):
    p = hal.Packer(description)
    cmd = hal.TickCommand()
    cmd.cartesian.delta[2] = 0.25          # numpy views write through
    cmd.base_twist = hal.BodyTwist([0.1, 0, 0, 0, 0, 0])
    cmd.gripper_commanded = True
    cmd.gripper_opening = 0.02
    np.testing.assert_array_equal(p.pack(cmd), p.pack(cartesian=hal.CartesianDelta(cmd.cartesian.delta),
                                                      body_twist=[0.1, 0, 0, 0, 0, 0], gripper=0.02))
    assert p.pack(cmd)[5] == 0.25


def test_joint_targets_travel_beside_the_slots(description):
    p = hal.Packer(description)
    cmd = hal.TickCommand()
    cmd.joints.arm = True
    cmd.joints.q = np.arange(11) * 0.01
    env = p.pack_env(cmd)
    assert env.size == 10 and env.joints.arm and not env.joints.base
    np.testing.assert_array_equal(env.joints.q, np.arange(11) * 0.01)


def test_wrong_vector_lengths_are_python_errors_not_reshapes(description):
    p = hal.Packer(description)
    with pytest.raises(ValueError, match="expected 6 values"):
        p.pack(cartesian=[0.1] * 5)
    with pytest.raises(ValueError, match="expected 6 values"):
        p.pack(body_twist=[0.1] * 7)
    with pytest.raises(hal.ConfigError):
        hal.Packer(description, "no_such_layout")


def test_unpack_inverts_pack(description, layout_name):
    p = hal.Packer(description, layout_name)
    cmd = hal.TickCommand()
    cmd.cartesian = hal.CartesianDelta([0.1, -0.2, 0.3, -0.4, 0.5, -0.6])
    cmd.base_twist = hal.BodyTwist([0.5, -0.25, 0, 0, 0, 0.75])
    cmd.gripper_commanded, cmd.gripper_opening = True, 0.05
    u = p.unpack(p.pack_env(cmd))
    assert u is not None and u.has_gripper
    np.testing.assert_allclose(u.cartesian.delta, cmd.cartesian.delta, atol=1e-12)
    np.testing.assert_allclose(u.base_twist.twist, cmd.base_twist.twist, atol=1e-12)
    assert u.gripper_opening == pytest.approx(0.05)
    assert p.unpack(hal.EnvAction([0.0] * (p.size + 1))) is None
    assert p.unpack(hal.EnvAction([float("nan")] * p.size)) is None


# ---- property: random valid commands pack into exactly the declared slices -------------------
unit = st.floats(-1.0, 1.0, allow_nan=False)
lin = st.floats(-1.0, 1.0, allow_nan=False)
ang = st.floats(-1.5, 1.5, allow_nan=False)
cartesian_rows = st.lists(st.lists(unit, min_size=6, max_size=6), min_size=1, max_size=64)
twist_rows = st.lists(st.tuples(lin, lin, ang).map(lambda t: [t[0], t[1], 0.0, 0.0, 0.0, t[2]]),
                      min_size=1, max_size=64)
gripper_rows = st.lists(st.floats(0.0, 0.08, allow_nan=False), min_size=1, max_size=64)


@settings(max_examples=150, deadline=None)
@given(layout=st.sampled_from(LAYOUTS), cart=st.none() | cartesian_rows,
       twist=st.none() | twist_rows, grip=st.none() | gripper_rows,
       trace=st.integers(1, 2**64 - 1), row=st.integers(0, 63))
def test_valid_decoded_commands_pack_into_exactly_the_declared_slices(
        description, decoder, layout, cart, twist, grip, trace, row):
    p = hal.Packer(description, layout)
    n = sum(x is not None for x in (cart, twist, grip)) or 1
    cmd = hal.TickCommand()
    cmd.trace_id = trace
    c_row, t_row, g_row = [0.0] * 6, [0.0] * 6, None
    if cart is not None:
        c = decoder.decode_cartesian_delta(cart, trace_id=trace, chunk_count=n, ee_name="panda_hand")
        assert isinstance(c, hal.CartesianDeltaChunk) and c.horizon == len(cart)
        np.testing.assert_array_equal(c.rows, cart)  # decoded as sent, not reshaped
        c_row = cart[row % len(cart)]
        cmd.cartesian = c.row(row % len(cart))
    if twist is not None:
        t = decoder.decode_body_twist(twist, trace_id=trace, chunk_count=n, frame_id="base_link")
        t_row = twist[row % len(twist)]
        cmd.base_twist = t.row(row % len(twist))
    if grip is not None:
        g = decoder.decode_gripper_position(grip, trace_id=trace, chunk_count=n)
        g_row = grip[row % len(grip)]
        cmd.gripper_commanded, cmd.gripper_opening = True, g.row(row % len(grip)).opening
    out = p.pack(cmd)
    assert out.shape == (p.size,) and out.dtype == np.float64
    np.testing.assert_array_equal(out, expected_slots(description.layout(layout), c_row, t_row, g_row))
    # the convenience form packs the same thing
    np.testing.assert_array_equal(out, p.pack(cartesian=c_row if cart is not None else None,
                                              body_twist=t_row if twist is not None else None,
                                              gripper=g_row))
