# Legacy flat chunk (pre-typed supervisors). data holds horizon * n_dof values, row-major.

# control_mode: the control surfaces, numbered for every mode-coded field of the project
uint8 JOINT_POSITION=1
uint8 CARTESIAN_DELTA=2
uint8 GRIPPER_POSITION=3
uint8 BODY_TWIST=4
ChunkHeader header
uint8 control_mode
uint32 n_dof
float64[] data
