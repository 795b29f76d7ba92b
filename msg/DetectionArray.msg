# Every person one sensor saw in one frame (possibly none).
std_msgs/Header header          # frame_id: the fixed frame; stamp: the cloud's stamp
string sensor_frame             # optical frame of the sensor
float64[9] intrinsics           # row-major K of the RGB camera the boxes refer to
uint32 image_width
uint32 image_height
float64[4] ground_plane         # a*x + b*y + c*z + d = 0 in sensor_frame, as used
rgbd_people_tracking/Detection[] detections
