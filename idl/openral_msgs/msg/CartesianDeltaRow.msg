float64[6] delta  # dx dy dz ax ay az, normalized [-1, 1] (OSC_POSE)
