# The floor as a plane a*x + b*y + c*z + d = 0 in header.frame_id (a sensor's optical frame).
std_msgs/Header header
float64[4] coefficients
string source        # how it was obtained: clicked, estimated, tf, file, parameter
