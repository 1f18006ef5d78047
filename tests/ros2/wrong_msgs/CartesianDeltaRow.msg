# Same names as openral_msgs, rows of int64: the wrong type the node must refuse.
int64[6] delta
