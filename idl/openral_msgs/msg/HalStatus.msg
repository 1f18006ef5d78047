# Published every status_every_ticks ticks. Conservation: received == applied + pending + sum(dropped).
# cmd_vel is counted apart from the chunks: cmd_vel_received == cmd_vel_applied + sum(cmd_vel_dropped).
std_msgs/Header header          # stamp = sim time
string backend                  # mujoco | twin
uint64 tick                     # ticks run so far
int64 sim_time_ns               # exactly tick * period_ns
int64 period_ns
uint64 physics_steps            # Backend::step calls that advanced time (one per tick)
uint64 overruns                 # ticks whose work ran past the next deadline
uint64 missed_ticks             # deadlines skipped because of overruns
int64 lateness_p50_ns
int64 lateness_p99_ns
int64 lateness_max_ns
int64 work_p50_ns
int64 work_p99_ns
int64 work_max_ns
uint64 received                 # chunks received (incl. refused and lost to a full queue)
uint64 applied                  # chunks of traces taken by the accumulator
uint64 pending                  # chunks waiting in incomplete traces
uint64[24] dropped              # per DropReason (see DropEvent.reason)
uint64 partial_flushes          # traces taken incomplete
uint64 cmd_vel_received         # rt/cmd_vel samples taken (accepted, refused or lost to a full queue)
uint64 publish_dropped          # tick records the publisher missed
uint64 last_applied_trace_id
uint64 trace_id                 # trace whose rows drove this tick (0 = none)
uint64 traces_taken
uint64 rejected_actions         # env actions the backend refused
uint64 diverged_steps           # physics steps restored after a non-finite state
uint64 drop_events_lost         # drop events counted but not published
bool watchdog_tripped
bool cmd_vel_active
float64[6] last_cartesian_delta
uint64 cmd_vel_applied          # accepted as the latest teleop twist
uint64[24] cmd_vel_dropped      # per DropReason, cmd_vel only (not in received/dropped above)
uint64 active_source            # the commanding source (node-local id of a writer participant), 0 = none yet
uint64 source_takeovers         # times a new source took over from the previous one
uint64 episode_id               # 0 before the first reset; +1 per reset performed
uint64 reset_request_id         # request_id of the last reset handled (done or refused), 0 = none
uint8 last_reset_result         # ResetRequest.RESULT_* / REFUSED_*
uint64 resets_refused           # requests refused, all reasons
int64 episode_start_ns          # sim time (stamp) of the first tick of the current episode
# Tick phases (latency breakdown): CLOCK_MONOTONIC of the node's host [ns], 0 = not taken
int64 tick_deadline_ns        # when this tick was due (0 in lockstep)
int64 tick_start_ns           # when it woke and began draining its input
int64 input_queued_ns         # latest time a chunk drained by this tick was queued by the reader (0 = none)
int64 step_start_ns           # accumulator resolved, action packed: backend step begins
int64 step_end_ns             # backend step (physics, joint limiter) returned
int64 record_queued_ns        # tick record handed to the publisher thread
int64 joint_states_write_ns   # publisher called dds_write for this tick's joint_states
int64 joint_states_written_ns # that dds_write returned
# Cameras (MuJoCo backend), in the node's camera order: frames published / skipped (rendering fell
# behind, or a write failed) since start. Frames seen = frames_rendered + frames_skipped.
string[] camera_names
uint64[] frames_rendered
uint64[] frames_skipped
# The rate each camera is published at [Hz]: the tick rate / its whole tick interval, which is
# the robot description's rate_hz rounded when that does not divide the tick rate.
float64[] camera_rate_hz
