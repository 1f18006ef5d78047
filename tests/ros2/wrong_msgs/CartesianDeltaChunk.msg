ChunkHeader header
CartesianDeltaRow[] rows  # 1..64
