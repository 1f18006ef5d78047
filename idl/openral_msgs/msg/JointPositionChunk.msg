# Exactly one of the three row sequences is non-empty; row k is for tick k (1..64 rows).
ChunkHeader header
JointRow7[] rows7
JointRow10[] rows10
JointRow11[] rows11
