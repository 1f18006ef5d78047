# Shared by every typed chunk of one policy action (one trace).

# Limits of every chunk: beyond them the node refuses it (BAD_HEADER, BAD_HORIZON)
uint8 MAX_CHUNK_COUNT=4   # chunk_count is 1..MAX_CHUNK_COUNT: one chunk per mode at most
uint8 MAX_NAME_LENGTH=32  # bytes of frame_id and of ee_name
uint8 MAX_HORIZON=64      # rows of one chunk, 1..MAX_HORIZON (row k for the k-th tick)

uint64 trace_id
uint64 seq  # this writer's own chunk number 1, 2, 3, ...; 0 = unsequenced (no gap detection)
uint8 chunk_count  # typed chunks in this trace, 1..MAX_CHUNK_COUNT
builtin_interfaces/Time stamp
string frame_id
string ee_name
