string label
string serial_number
CameraModel model
float64[7] t_device_camera
