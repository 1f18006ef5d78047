ChunkHeader header
float64[] opening  # panda_gripper opening [m], one per row, 1..64
