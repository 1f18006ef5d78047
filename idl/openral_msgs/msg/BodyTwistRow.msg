float64[6] twist  # vx vy vz [m/s] wx wy wz [rad/s], base frame
