# One per refused chunk. reason indexes HalStatus.dropped (24 slots; values are append-only).

# Drop reasons: the values of `reason`. The node's DropReason, drop_reason_name() and the
# Python clients' names are generated from these lines (idl/cmake/msg_constants.py).
uint8 NON_FINITE=0          # a NaN or Inf in the payload
uint8 OUT_OF_RANGE=1        # a value outside the robot description's limits
uint8 WRONG_WIDTH=2         # row width not accepted for the mode (or several joint widths at once)
uint8 UNKNOWN_MODE=3        # legacy control_mode not one of the four surfaces
uint8 BAD_HORIZON=4         # zero rows, more than 64 rows, or data not a whole number of rows
uint8 BAD_HEADER=5          # chunk_count outside 1..4, trace_id 0, or a name too long
uint8 UNKNOWN_FRAME=6       # frame_id not declared by the robot description
uint8 UNKNOWN_EE=7          # ee_name not declared by the robot description
uint8 NON_PLANAR_TWIST=8    # body twist with nonzero vz, wx or wy on a planar base
uint8 STALE=9               # trace_id <= the last applied trace
uint8 DUPLICATE=10          # the same (trace, mode) twice
uint8 INCONSISTENT=11       # header fields disagree inside a trace
uint8 OVERFLOW=12           # more pending traces than capacity; the oldest goes
uint8 SUPERSEDED=13         # a newer trace was taken in the same tick
uint8 QUEUE_FULL=14         # the DDS-to-tick queue was full
uint8 WRONG_TYPE=15         # the writer's RIHS01 type hash differs from ours (or is absent)
uint8 TOO_OLD=16            # stamp older than max_command_age
uint8 FROM_FUTURE=17        # stamp further ahead than max_clock_skew
uint8 SOURCE_CONFLICT=18    # a second source while another one commands
uint8 LOST_IN_TRANSIT=19    # DDS reports a sample lost before the reader (SAMPLE_LOST)
uint8 SEQUENCE_GAP=20       # a gap in a writer's header.seq: sent, never taken
uint8 EPISODE_RESET=21      # pending when an episode reset cleared the accumulator

std_msgs/Header header
uint64 tick
uint64 trace_id
uint8 mode
uint8 reason
string reason_name
uint32 expected_width
uint32 received_width
