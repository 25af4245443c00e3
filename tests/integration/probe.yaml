# Config of `swap_msg_probe check` (the wire round-trip checker).
timeout_s: 60                 # [s] give up after this long
expected_cloud_points: 65536  # [-] size of the segmented cloud sample
