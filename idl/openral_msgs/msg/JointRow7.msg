float64[7] q  # panda_joint1..7 [rad]
