# One view a recommendation offers, with the move that takes the current RGB camera there,
# levelled by gravity (guidance::Turn): yaw + left, pitch + up, steps in the current camera's
# levelled frame.
int32 shell_index  # in the snippet's shell (names the same pose as nbv_label's)
int32 kept_index  # into the kept candidates
float64[7] t_world_cam  # RDF camera pose
float32 expected_score  # VIN, in [0, 1]
float32 expected_rri
float64 yaw_left_deg
float64 pitch_up_deg
float64 forward_m
float64 left_m
float64 up_m
