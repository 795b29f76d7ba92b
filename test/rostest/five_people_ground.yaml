# The floor of five_people.pcd (shared/data/README.md), for ground:=file in malformed_input.test.
ground_plane: [-0.0103586, 0.997011, 0.0765573, -1.26614]
frame_id: camera_rgb_optical_frame
