"""The trace-id accumulator from Python (the class the node's tick runs): docs/design.md §5 rules and
conservation under random interleavings (hypothesis)."""

import numpy as np
import openral_hal as h
from hypothesis import given, settings
from hypothesis import strategies as st

R = h.DropReason


def cart(trace, count, dx=0.1, rows=1, stamp=5):
    return h.CartesianDeltaChunk(np.tile([dx, 0, 0, 0, 0, 0], (rows, 1)), trace_id=trace, chunk_count=count, stamp_ns=stamp)


def twist(trace, count, vx=0.1, rows=1, stamp=5):
    return h.BodyTwistChunk(np.tile([vx, 0, 0, 0, 0, 0], (rows, 1)), trace_id=trace, chunk_count=count, stamp_ns=stamp)


def grip(trace, count, opening=0.04, rows=1, stamp=5):
    return h.GripperPositionChunk(np.full((rows, 1), opening), trace_id=trace, chunk_count=count, stamp_ns=stamp)


def test_three_typed_chunks_of_one_trace_merge_into_one_tick_command():
    acc = h.Accumulator()
    for c in (cart(1, 3, 0.5), twist(1, 3, 0.2), grip(1, 3, 0.03)):
        acc.offer(c)
    cmd = acc.resolve()
    assert cmd.trace_id == 1
    assert cmd.cartesian.delta[0] == 0.5 and cmd.base_twist.twist[0] == 0.2
    assert cmd.gripper_commanded and cmd.gripper_opening == 0.03
    assert acc.counters.applied == 3 and acc.counters.conserved()


def test_partial_trace_flushes_after_max_wait_and_is_counted():
    acc = h.Accumulator(h.AccumulatorConfig(max_wait_ticks=2))
    acc.offer(cart(1, 3))
    assert [acc.resolve().trace_id for _ in range(3)] == [0, 0, 1]
    assert acc.counters.partial_flushes == 1


def test_stale_duplicate_inconsistent_and_overflow_drops_carry_their_reason():
    acc = h.Accumulator(h.AccumulatorConfig(pending_capacity=1))
    acc.offer(cart(5, 1))
    acc.resolve()
    acc.offer(cart(4, 1))             # STALE
    acc.offer(cart(6, 2))
    acc.offer(cart(6, 2))             # DUPLICATE
    acc.offer(twist(6, 3))            # INCONSISTENT (chunk_count)
    acc.offer(cart(7, 2))             # OVERFLOW of trace 6
    reasons = [r.reason for r in acc.drain_drops()]
    assert reasons == [R.STALE, R.DUPLICATE, R.INCONSISTENT, R.OVERFLOW]
    assert acc.counters.conserved()


def test_cmd_vel_drives_the_base_alone_and_never_clears_the_watchdog():
    acc = h.Accumulator(h.AccumulatorConfig(cmd_vel_timeout_ticks=2, command_timeout_ticks=4))
    acc.offer_cmd_vel(vx=0.7)
    cmds = [acc.resolve() for _ in range(3)]
    assert [c.base_twist.twist[0] for c in cmds] == [0.7, 0.7, 0.0]  # expires after 2 ticks
    assert all(c.watchdog_tripped and c.joints.hold_arm for c in cmds)  # no policy trace yet
    assert acc.counters.cmd_vel_received == acc.counters.cmd_vel_applied == 1
    assert acc.counters.received == 0  # teleop is not a chunk


chunk_strategy = st.tuples(
    st.integers(1, 40),                  # trace id
    st.integers(1, 4),                   # chunk_count
    st.sampled_from(["cart", "twist", "grip", "joints"]),
    st.integers(1, 3),                   # rows
    st.sampled_from([5, 6]),             # stamp (sometimes inconsistent)
)


@settings(max_examples=150, deadline=None)
@given(
    ticks=st.lists(st.lists(chunk_strategy, max_size=6), min_size=1, max_size=40),
    capacity=st.integers(1, 4),
    max_wait=st.integers(0, 3),
)
def test_conservation_holds_under_random_interleavings(ticks, capacity, max_wait):
    acc = h.Accumulator(h.AccumulatorConfig(pending_capacity=capacity, max_wait_ticks=max_wait))
    offered = 0
    for chunks in ticks:
        for trace, count, kind, rows, stamp in chunks:
            if kind == "cart":
                acc.offer(cart(trace, count, rows=rows, stamp=stamp))
            elif kind == "twist":
                acc.offer(twist(trace, count, rows=rows, stamp=stamp))
            elif kind == "grip":
                acc.offer(grip(trace, count, rows=rows, stamp=stamp))
            else:
                acc.offer(h.JointPositionChunk7(np.zeros((rows, 7)), trace_id=trace, chunk_count=count, stamp_ns=stamp))
            offered += 1
            assert acc.counters.conserved()
        cmd = acc.resolve()
        assert cmd.trace_id == 0 or cmd.trace_id == acc.counters.last_applied_trace_id
        events = acc.drain_drops()
        assert all(isinstance(e.reason, h.DropReason) for e in events)
    c = acc.counters
    assert c.received == offered
    assert c.received == c.applied + c.pending + sum(c.dropped)
