"""Decoder from Python: each decode_* builds the idlc-generated C sample and runs the node's
C++ decoder on it. Per-mode decoding, every refusal reason with its widths, the legacy flat
ActionChunk_ rules, and property tests: valid chunks decode exactly as sent, invalid ones are
refused with the right reason (raised as openral_hal.Refused) -- never reshaped, never a crash."""

from __future__ import annotations

import math

import numpy as np
import openral_hal as hal
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from openral_hal import DropReason as R
from openral_hal import Mode

READY7 = [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4]
ROW10 = [0.5, -0.5, 0.1, *READY7]
ROW11 = [*ROW10, 0.04]
CART = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6]
TWIST = [0.5, -0.3, 0.0, 0.0, 0.0, 1.2]


def refused(fn, *args, **kwargs) -> hal.Refused:
    with pytest.raises(hal.Refused) as e:
        fn(*args, **kwargs)
    return e.value


# ---- accepted chunks ------------------------------------------------------------------------------
@pytest.mark.parametrize("width,row,cls", [(7, READY7, hal.JointPositionChunk7),
                                           (10, ROW10, hal.JointPositionChunk10),
                                           (11, ROW11, hal.JointPositionChunk11)])
def test_joint_chunk_of_each_width_decodes_to_its_typed_chunk(decoder, width, row, cls):
    c = decoder.decode_joint_position(**{f"rows{width}": [row, row]}, trace_id=3, chunk_count=2)
    assert isinstance(c, cls) and c.mode == Mode.JOINT_POSITION and c.width == width
    assert c.horizon == 2
    np.testing.assert_array_equal(c.rows, [row, row])
    assert isinstance(c.row(0), getattr(hal, f"JointPositions{width}"))


def test_cartesian_chunk_decodes_rows_and_header(decoder):
    c = decoder.decode_cartesian_delta([CART, [0.0] * 6], trace_id=42, chunk_count=3,
                                       frame_id="panda_link0", ee_name="panda_hand",
                                       stamp_ns=1_700_000_000_123_456_789)
    assert isinstance(c, hal.CartesianDeltaChunk) and c.horizon == 2
    np.testing.assert_array_equal(c.rows[0], CART)
    h = c.header
    assert (h.trace_id, h.chunk_count, h.frame_id, h.ee_name, h.stamp_ns) == (
        42, 3, "panda_link0", "panda_hand", 1_700_000_000_123_456_789)
    assert c.row(0) == hal.CartesianDelta(CART)


def test_gripper_chunk_decodes_openings_in_metres(decoder):
    c = decoder.decode_gripper_position([0.0, 0.04, 0.08])
    assert isinstance(c, hal.GripperPositionChunk) and c.horizon == 3
    assert [c.row(k).opening for k in range(3)] == [0.0, 0.04, 0.08]


def test_body_twist_chunk_decodes_planar_twist(decoder):
    c = decoder.decode_body_twist([TWIST], frame_id="base_link")
    assert isinstance(c, hal.BodyTwistChunk)
    np.testing.assert_array_equal(c.row(0).twist, TWIST)


def test_negative_stamp_round_trips(decoder):
    c = decoder.decode_gripper_position([0.01], stamp_ns=-1)
    assert c.header.stamp_ns == -1


# ---- every refusal reason ---------------------------------------------------------------------------
def test_refused_is_a_value_error_carrying_the_refusal(decoder):
    e = refused(decoder.decode_cartesian_delta, [[float("nan")] * 6], trace_id=77)
    assert isinstance(e, ValueError)
    assert e.reason == R.NON_FINITE and e.trace_id == 77 and e.mode == int(Mode.CARTESIAN_DELTA)
    assert (e.expected_width, e.received_width) == (6, 6)
    assert str(e).startswith("NON_FINITE: CARTESIAN_DELTA chunk of trace 77 refused")
    assert e.refusal.reason == R.NON_FINITE


@pytest.mark.parametrize("call,reason,widths", [
    (lambda d: d.decode_body_twist([[math.inf, 0, 0, 0, 0, 0]]), R.NON_FINITE, (6, 6)),
    (lambda d: d.decode_gripper_position([0.09]), R.OUT_OF_RANGE, (1, 1)),
    (lambda d: d.decode_cartesian_delta([[1.0001, 0, 0, 0, 0, 0]]), R.OUT_OF_RANGE, (6, 6)),
    (lambda d: d.decode_body_twist([[1.01, 0, 0, 0, 0, 0]]), R.OUT_OF_RANGE, (6, 6)),
    (lambda d: d.decode_joint_position(rows7=[[3.0] + READY7[1:]]), R.OUT_OF_RANGE, (7, 7)),
    (lambda d: d.decode_joint_position(rows7=[READY7], rows11=[ROW11]), R.WRONG_WIDTH, (11, 18)),
    (lambda d: d.decode_joint_position(), R.WRONG_WIDTH, (11, 0)),
    (lambda d: d.decode_legacy(9, 6, [0.0] * 6), R.UNKNOWN_MODE, (0, 6)),
    (lambda d: d.decode_cartesian_delta([]), R.BAD_HORIZON, (6, 6)),
    (lambda d: d.decode_gripper_position([0.01] * 65), R.BAD_HORIZON, (1, 1)),
    (lambda d: d.decode_cartesian_delta([CART], trace_id=0), R.BAD_HEADER, (6, 6)),
    (lambda d: d.decode_cartesian_delta([CART], chunk_count=0), R.BAD_HEADER, (6, 6)),
    (lambda d: d.decode_cartesian_delta([CART], chunk_count=5), R.BAD_HEADER, (6, 6)),
    (lambda d: d.decode_cartesian_delta([CART], frame_id="x" * 33), R.BAD_HEADER, (6, 6)),
    (lambda d: d.decode_cartesian_delta([CART], frame_id="map"), R.UNKNOWN_FRAME, (6, 6)),
    (lambda d: d.decode_cartesian_delta([CART], frame_id="base"), R.UNKNOWN_FRAME, (6, 6)),
    (lambda d: d.decode_gripper_position([0.01], ee_name="left_hand"), R.UNKNOWN_EE, (1, 1)),
    (lambda d: d.decode_body_twist([[0.1, 0, 0.1, 0, 0, 0]]), R.NON_PLANAR_TWIST, (6, 6)),
    (lambda d: d.decode_body_twist([[0.1, 0, 0, 0.1, 0, 0]]), R.NON_PLANAR_TWIST, (6, 6)),
    (lambda d: d.decode_body_twist([[0.1, 0, 0, 0, -0.1, 0]]), R.NON_PLANAR_TWIST, (6, 6)),
], ids=lambda v: v.name if isinstance(v, R) else None)
def test_every_refusal_reason_is_raised_with_its_widths(decoder, call, reason, widths):
    e = refused(call, decoder)
    assert e.reason == reason, str(e)
    assert (e.expected_width, e.received_width) == widths
    assert hal.drop_reason_name(reason) in str(e)


def test_name_length_is_bounded_before_it_is_looked_up(decoder):
    name = "f" * hal.MAX_NAME_LENGTH  # fits a typed chunk, but is not a declared frame
    assert refused(decoder.decode_cartesian_delta, [CART], frame_id=name).reason == R.UNKNOWN_FRAME
    assert refused(decoder.decode_cartesian_delta, [CART], frame_id=name + "f").reason \
        == R.BAD_HEADER
    assert refused(decoder.decode_cartesian_delta, [CART], ee_name="e" * 1000).reason == R.BAD_HEADER


def test_header_is_checked_before_horizon_and_values(decoder):
    assert refused(decoder.decode_cartesian_delta, [], trace_id=0).reason == R.BAD_HEADER
    assert refused(decoder.decode_cartesian_delta, [[math.nan] * 6], frame_id="mars").reason \
        == R.UNKNOWN_FRAME


def test_finiteness_then_planarity_then_ranges(decoder):
    assert refused(decoder.decode_body_twist, [[9.0, 0, 1, 0, 0, math.nan]]).reason == R.NON_FINITE
    assert refused(decoder.decode_body_twist, [[9.0, 0, 1, 0, 0, 0]]).reason == R.NON_PLANAR_TWIST
    assert decoder.decode_body_twist([[0.1, 0, -0.0, 0, 0, 0]]).horizon == 1  # -0.0 is planar


def test_exactly_max_horizon_rows_are_accepted(decoder):
    assert decoder.decode_cartesian_delta([CART] * hal.MAX_HORIZON).horizon == 64
    assert refused(decoder.decode_cartesian_delta, [CART] * 65).reason == R.BAD_HORIZON


def test_a_typed_row_of_the_wrong_width_is_a_python_error_not_a_reshape(decoder):
    with pytest.raises(ValueError, match=r"expected shape \(horizon, 6\)"):
        decoder.decode_cartesian_delta([[0.1] * 5])
    with pytest.raises(ValueError, match=r"expected shape \(horizon, 7\)"):
        decoder.decode_joint_position(rows7=[READY7 + [0.0]])
    with pytest.raises(ValueError, match=r"expected shape"):
        decoder.decode_body_twist(TWIST)  # one row must still be 2-D


# ---- legacy flat ActionChunk_ ----------------------------------------------------------------------
LEGACY = {  # mode -> (accepted widths, a valid row per width)
    Mode.JOINT_POSITION: {7: READY7, 10: ROW10, 11: ROW11},
    Mode.CARTESIAN_DELTA: {6: CART},
    Mode.GRIPPER_POSITION: {1: [0.02]},
    Mode.BODY_TWIST: {6: TWIST},
}
LEGACY_EXPECTED = {Mode.JOINT_POSITION: 11, Mode.CARTESIAN_DELTA: 6, Mode.GRIPPER_POSITION: 1,
                   Mode.BODY_TWIST: 6}


def typed_decode(decoder, mode, width, rows, **hdr):
    if mode == Mode.JOINT_POSITION:
        return decoder.decode_joint_position(**{f"rows{width}": rows}, **hdr)
    if mode == Mode.CARTESIAN_DELTA:
        return decoder.decode_cartesian_delta(rows, **hdr)
    if mode == Mode.GRIPPER_POSITION:
        return decoder.decode_gripper_position([r[0] for r in rows], **hdr)
    return decoder.decode_body_twist(rows, **hdr)


@pytest.mark.parametrize("mode,width", [(m, w) for m, ws in LEGACY.items() for w in ws],
                         ids=lambda v: v.name if isinstance(v, Mode) else str(v))
def test_legacy_right_width_decodes_like_the_typed_path(decoder, mode, width):
    row = LEGACY[mode][width]
    rows = [row, row, row]
    flat = np.array(rows).ravel()
    legacy = decoder.decode_legacy(mode, width, flat, trace_id=5, chunk_count=2, ee_name="panda_hand")
    typed = typed_decode(decoder, mode, width, rows, trace_id=5, chunk_count=2, ee_name="panda_hand")
    assert type(legacy) is type(typed) and legacy == typed
    assert legacy.horizon == 3
    np.testing.assert_array_equal(legacy.rows, rows)
    # an int control_mode is the same as the enum
    assert decoder.decode_legacy(int(mode), width, flat, trace_id=5, chunk_count=2,
                                 ee_name="panda_hand") == legacy


@pytest.mark.parametrize("mode", list(LEGACY), ids=lambda m: m.name)
def test_legacy_wrong_width_is_refused_with_both_widths_and_never_reshaped(decoder, mode):
    for n in range(0, 14):
        if n in LEGACY[mode]:
            continue
        e = refused(decoder.decode_legacy, mode, n, [0.0] * (max(n, 1) * 2), trace_id=11)
        assert e.reason == R.WRONG_WIDTH, (n, str(e))
        assert (e.expected_width, e.received_width) == (LEGACY_EXPECTED[mode], n)
        assert e.mode == int(mode) and e.trace_id == 11


def test_legacy_partial_row_is_refused_as_bad_horizon(decoder):
    e = refused(decoder.decode_legacy, Mode.CARTESIAN_DELTA, 6, [0.0] * 7)
    assert e.reason == R.BAD_HORIZON and (e.expected_width, e.received_width) == (6, 6)
    assert refused(decoder.decode_legacy, Mode.GRIPPER_POSITION, 1, []).reason == R.BAD_HORIZON
    assert refused(decoder.decode_legacy, Mode.GRIPPER_POSITION, 1, [0.0] * 65).reason \
        == R.BAD_HORIZON


def test_legacy_mode_is_checked_before_width_and_width_before_horizon(decoder):
    assert refused(decoder.decode_legacy, 0, 5, [0.0] * 7).reason == R.UNKNOWN_MODE
    assert refused(decoder.decode_legacy, Mode.BODY_TWIST, 5, [0.0] * 7).reason == R.WRONG_WIDTH


def test_legacy_control_mode_must_fit_uint8(decoder):
    with pytest.raises(ValueError, match="uint8"):
        decoder.decode_legacy(256, 6, [0.0] * 6)


# ---- validate(): typed chunks built in Python --------------------------------------------------------
def test_validate_accepts_decoded_chunks_and_refuses_hand_built_bad_ones(decoder):
    decoder.validate(decoder.decode_cartesian_delta([CART]))
    ok = hal.BodyTwistChunk([TWIST], trace_id=4)
    decoder.validate(ok)
    cases = [
        (hal.BodyTwistChunk([TWIST], trace_id=0), R.BAD_HEADER),
        (hal.BodyTwistChunk([[0, 0, 0.5, 0, 0, 0]]), R.NON_PLANAR_TWIST),
        (hal.GripperPositionChunk([0.1]), R.OUT_OF_RANGE),
        (hal.CartesianDeltaChunk([[math.nan] * 6]), R.NON_FINITE),
        (hal.JointPositionChunk7(np.zeros((0, 7))), R.BAD_HORIZON),
        (hal.CartesianDeltaChunk([CART], ee_name="gripper"), R.UNKNOWN_EE),
    ]
    for chunk, reason in cases:
        assert refused(decoder.validate, chunk).reason == reason, chunk


# ---- properties -----------------------------------------------------------------------------------
def joint_row_strategy(description, width):
    first = 3 if width == 7 else 0
    js = description.joints[first:first + width]
    return st.tuples(*(st.floats(j.lower, j.upper, allow_nan=False) for j in js)).map(list)


@st.composite
def valid_chunk(draw, description):
    """(mode, width, rows) of a chunk the description accepts."""
    mode = draw(st.sampled_from(list(LEGACY)))
    width = draw(st.sampled_from(sorted(LEGACY[mode])))
    if mode == Mode.JOINT_POSITION:
        row = joint_row_strategy(description, width)
    elif mode == Mode.CARTESIAN_DELTA:
        row = st.lists(st.floats(-1, 1, allow_nan=False), min_size=6, max_size=6)
    elif mode == Mode.GRIPPER_POSITION:
        row = st.floats(0.0, 0.08, allow_nan=False).map(lambda g: [g])
    else:
        lin, ang = st.floats(-1, 1, allow_nan=False), st.floats(-1.5, 1.5, allow_nan=False)
        row = st.tuples(lin, lin, ang).map(lambda t: [t[0], t[1], 0.0, 0.0, 0.0, t[2]])
    rows = draw(st.lists(row, min_size=1, max_size=64))
    return mode, width, rows


HEADERS = st.fixed_dictionaries({
    "trace_id": st.integers(1, 2**64 - 1), "chunk_count": st.integers(1, 4),
    "frame_id": st.sampled_from(["", "base_link", "panda_link0", "world"]),
    "ee_name": st.sampled_from(["", "panda_hand"]),
    "stamp_ns": st.integers(-2**31 * 10**9, (2**31 - 1) * 10**9),
})


@settings(max_examples=300, deadline=None)
@given(data=st.data(), hdr=HEADERS, legacy=st.booleans())
def test_random_valid_chunks_decode_exactly_as_sent(description, decoder, data, hdr, legacy):
    mode, width, rows = data.draw(valid_chunk(description))
    surface_frames = {hal.Mode.BODY_TWIST: description.body_twist_frames,
                      hal.Mode.CARTESIAN_DELTA: description.cartesian_delta_frames}.get(mode)
    if surface_frames and hdr["frame_id"] not in ("", *surface_frames):
        hdr = {**hdr, "frame_id": data.draw(st.sampled_from(surface_frames))}
    if legacy:
        c = decoder.decode_legacy(mode, width, np.array(rows).ravel(), **hdr)
    else:
        c = typed_decode(decoder, mode, width, rows, **hdr)
    assert c.mode == mode and c.width == width and c.horizon == len(rows)
    np.testing.assert_array_equal(c.rows, rows)
    h = c.header
    assert (h.trace_id, h.chunk_count, h.frame_id, h.ee_name, h.stamp_ns) == (
        hdr["trace_id"], hdr["chunk_count"], hdr["frame_id"], hdr["ee_name"], hdr["stamp_ns"])
    decoder.validate(c)


FAULTS = ["nan", "inf", "out_of_range", "empty", "too_long", "non_planar", "wrong_legacy_width",
          "partial_row", "trace_zero", "chunk_count", "unknown_frame", "unknown_ee", "unknown_mode"]


def out_of_range(description, mode, width, col):
    """A finite value just outside what the description accepts at column `col`."""
    if mode == Mode.JOINT_POSITION:
        j = description.joints[(3 if width == 7 else 0) + col]
        return j.upper + max(1e-9, abs(j.upper) * 1e-9)
    if mode == Mode.CARTESIAN_DELTA:
        return -(description.max_cartesian_delta + 1e-9)
    if mode == Mode.GRIPPER_POSITION:
        return -1e-9
    return description.max_angular_speed + 1e-9 if col == 5 else description.max_linear_speed + 1e-9


@settings(max_examples=400, deadline=None)
@given(data=st.data(), fault=st.sampled_from(FAULTS), legacy=st.booleans())
def test_random_invalid_chunks_are_refused_with_the_right_reason(description, decoder, data, fault,
                                                                 legacy):
    mode, width, rows = data.draw(valid_chunk(description))
    rows = [list(r) for r in rows]
    hdr = {"trace_id": 9, "chunk_count": 1}
    k = data.draw(st.integers(0, len(rows) - 1))
    planar_cols = [0, 1, 5] if mode == Mode.BODY_TWIST else list(range(width))
    col = data.draw(st.sampled_from(planar_cols))
    n_dof, flat = width, None
    if fault in ("nan", "inf"):
        rows[k][col] = data.draw(st.sampled_from([math.nan, -math.nan])) if fault == "nan" \
            else data.draw(st.sampled_from([math.inf, -math.inf]))
        expected = R.NON_FINITE
    elif fault == "out_of_range":
        rows[k][col] = out_of_range(description, mode, width, col)
        expected = R.OUT_OF_RANGE
    elif fault == "empty":
        rows = []
        expected = R.BAD_HORIZON if (legacy or mode != Mode.JOINT_POSITION) else R.WRONG_WIDTH
    elif fault == "too_long":
        rows = (rows * 65)[:data.draw(st.integers(65, 130))]
        expected = R.BAD_HORIZON
    elif fault == "non_planar":
        assume(mode == Mode.BODY_TWIST)
        rows[k][data.draw(st.sampled_from([2, 3, 4]))] = data.draw(
            st.floats(-1, 1, allow_nan=False).filter(lambda v: v != 0))
        expected = R.NON_PLANAR_TWIST
    elif fault == "wrong_legacy_width":
        legacy = True
        n_dof = data.draw(st.integers(0, 64).filter(lambda n: n not in LEGACY[mode]))
        flat = np.array(rows).ravel()
        expected = R.WRONG_WIDTH
    elif fault == "partial_row":
        assume(width > 1)  # a 1-wide payload is always whole rows
        legacy = True
        flat = np.array(rows).ravel()[:-1]  # drop the last value: not a whole number of rows
        expected = R.BAD_HORIZON
    elif fault == "trace_zero":
        hdr["trace_id"] = 0
        expected = R.BAD_HEADER
    elif fault == "chunk_count":
        hdr["chunk_count"] = data.draw(st.sampled_from([0, 5, 255]))
        expected = R.BAD_HEADER
    elif fault == "unknown_frame":
        hdr["frame_id"] = data.draw(st.text("abcxyz_", min_size=1, max_size=32).filter(
            lambda s: s not in description.frames))
        expected = R.UNKNOWN_FRAME
    elif fault == "unknown_ee":
        hdr["ee_name"] = data.draw(st.text("abcxyz_", min_size=1, max_size=32).filter(
            lambda s: s not in description.end_effectors))
        expected = R.UNKNOWN_EE
    else:  # unknown_mode
        legacy = True
        mode = data.draw(st.integers(0, 255).filter(lambda m: m not in (1, 2, 3, 4)))
        expected = R.UNKNOWN_MODE

    with pytest.raises(hal.Refused) as e:
        if legacy:
            payload = flat if flat is not None else np.array(rows, dtype=np.float64).ravel()
            decoder.decode_legacy(int(mode), n_dof, payload, **hdr)
        else:
            typed_decode(decoder, mode, width, rows if rows else np.zeros((0, width)), **hdr)
    assert e.value.reason == expected, f"{fault}: {e.value}"
    assert e.value.trace_id == hdr["trace_id"]
    if fault == "wrong_legacy_width":
        assert (e.value.expected_width, e.value.received_width) == (LEGACY_EXPECTED[mode], n_dof)
