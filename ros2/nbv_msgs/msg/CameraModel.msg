string model  # "pinhole" | "fisheye624"
int32 width
int32 height
float64[] params  # 4 or 15
float64 valid_radius_px
float64 max_solid_angle_rad
