float64[11] q  # JointRow10 + panda_gripper opening [m]
