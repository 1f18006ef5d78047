float64[10] q  # base_x [m], base_y [m], base_yaw [rad], panda_joint1..7 [rad]
