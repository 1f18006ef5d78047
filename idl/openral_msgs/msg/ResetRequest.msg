# Ends the current episode at a tick boundary and starts the next one from an initial state
# (sim backends only). The node answers in HalStatus: reset_request_id echoes request_id and
# last_reset_result says what happened; episode_id counts the resets performed.

# Result codes echoed in HalStatus.last_reset_result
uint8 RESULT_NONE=0
uint8 RESULT_DONE=1
uint8 REFUSED_NOT_HELD=2     # real-time run and the watchdog does not hold the robot
uint8 REFUSED_INVALID=3      # non-finite / out-of-limits initial state, request_id 0
uint8 REFUSED_UNSUPPORTED=4  # backend has no reset (configuration)

uint64 request_id            # > 0; echoed in HalStatus.reset_request_id
uint64 seed                  # draws the initial state from the declared ranges
bool has_initial_state       # true: the three fields below are the state, nothing is drawn
float64[3] base_pose         # x [m], y [m], yaw [rad]
float64[7] arm_joints        # panda_joint1..7 [rad]
float64[7] object_pose       # x, y, z [m], qx, qy, qz, qw (ROS order)
