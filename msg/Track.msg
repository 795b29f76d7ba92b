# One tracked person, in the fixed frame of the enclosing TrackArray.
uint8 NEW=0        # not yet confirmed by enough detections
uint8 VISIBLE=1    # associated with a detection recently
uint8 OCCLUDED=2   # predicted only: probably behind someone or something
uint32 id
uint8 state
geometry_msgs/Point position    # floor point (z = 0)
geometry_msgs/Vector3 velocity  # m/s on the floor plane
float64[16] covariance          # row-major 4x4 over (x, y, vx, vy)
float32 height                  # metres
float64 age                     # seconds since the track was created
float64 time_since_detection    # seconds since the last associated detection
float32 confidence              # detector confidence of the last associated detection
bool has_box                    # box is valid for this frame's image (sensor_frame)
bool truncated                  # the last associated detection was truncated: the person is so close
                                # that the head is above the image (Detection.truncated)
bool box_predicted              # the box is where the predicted position projects (not seen in this
                                # frame: occluded or missed), not an associated detection's box
string sensor_frame             # sensor whose image the box refers to
sensor_msgs/RegionOfInterest box
