std_msgs/Header header          # frame_id: the fixed frame
rgbd_people_tracking/Track[] tracks
