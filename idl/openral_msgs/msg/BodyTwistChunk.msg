ChunkHeader header
BodyTwistRow[] rows  # 1..64
