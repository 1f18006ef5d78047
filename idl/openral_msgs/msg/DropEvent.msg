# One per refused chunk. reason indexes HalStatus.dropped.
std_msgs/Header header
uint64 tick
uint64 trace_id
uint8 mode
uint8 reason
string reason_name
uint32 expected_width
uint32 received_width
