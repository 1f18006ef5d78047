# Shared by every typed chunk of one policy action (one trace).
uint64 trace_id
uint64 seq  # this writer's own chunk number 1, 2, 3, ...; 0 = unsequenced (no gap detection)
uint8 chunk_count  # typed chunks in this trace, 1..4
builtin_interfaces/Time stamp
string frame_id
string ee_name
