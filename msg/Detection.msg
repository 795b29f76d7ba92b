# One person seen by one sensor. Points are in the fixed frame of the enclosing
# DetectionArray (z up, z = 0 on the floor), taken with tf at the cloud's stamp.
string sensor_frame             # optical frame of the sensor that saw the person
time stamp                      # stamp of the cloud the person was found in
geometry_msgs/Point centroid    # centre of the person's points
geometry_msgs/Point top         # highest point (top of the head)
geometry_msgs/Point bottom      # the centroid projected onto the floor
float32 distance                # from the sensor to the centroid, metres
float32 height                  # top above the floor, metres
sensor_msgs/RegionOfInterest box  # person box in the RGB image, pixels
float32 confidence              # HOG classifier score (higher is more person-like; its scale is the classifier's)
float32 evidence                # the same score on a classifier-independent scale: 0 at the
                                # classifier's reference threshold, 1 at a typical person (people_detector.h)
bool fully_visible              # the box lies inside the image and the feet are seen
bool truncated                  # the head is above the image (a person close to the sensor): found by
                                # the trunk's depth shape, not HOG; height and top are the visible top,
                                # confidence is that shape score (0..1), the box starts at the image's top
# Appearance descriptor: a normalized colour histogram of the person's points
# (bins_per_channel^3 bins, RGB order), in place of the raw image patch.
uint8 histogram_bins_per_channel
float32[] color_histogram
