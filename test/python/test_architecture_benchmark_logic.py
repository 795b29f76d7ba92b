"""The architecture benchmark's bookkeeping, without ROS: the zero-copy proof read from the nodelets'
debug log, bandwidth arithmetic, the tables it prints, and the screenshot colour check."""
import numpy as np

from rgbd_people_tracking_tooling.architecture.benchmark import (RateResult, table1_markdown, table2_markdown,
                                                                 zero_copy_hops)
from rgbd_people_tracking_tooling.architecture.screenshots import colour_for_id, colour_pixels
from rgbd_people_tracking_tooling.architecture.topic_bandwidth import TrafficCounter

LOG = """\
[DEBUG] [1797195333.1, 1600000000.03]: voxel_filter: publish cloud 0x55d0aa00 stamp 1600000000033333
[DEBUG] [1797195333.1, 1600000000.03]: people_detector: receive cloud 0x55d0aa00 stamp 1600000000033333
[DEBUG] [1797195333.1, 1600000000.03]: people_detector: publish detections 0x7f0001 stamp 1600000000033333333
[DEBUG] [1797195333.1, 1600000000.03]: tracker: receive detections 0x7f0001 stamp 1600000000033333333
[DEBUG] [1797195333.2, 1600000000.06]: voxel_filter: publish cloud 0x55d0bb00 stamp 1600000000066666
[DEBUG] [1797195333.2, 1600000000.06]: people_detector: receive cloud 0x61aa0000 stamp 1600000000066666
[ INFO] [1797195333.2, 1600000000.06]: something else
[DEBUG] [1797195333.3, 1600000000.10]: voxel_filter: publish cloud 0x55d0cc00 stamp 1600000000100000
"""


def test_zero_copy_counts_hops_where_both_sides_saw_the_same_object():
    hops = zero_copy_hops(LOG)
    frames, same, example = hops['voxel_grid/output']
    assert (frames, same) == (2, 1)  # the third cloud never reached the detector: not compared
    assert example == ('0x55d0aa00', '0x55d0aa00')
    assert hops['/detector/output'][:2] == (1, 1)


def test_bandwidth_is_mean_size_times_measured_rate():
    counter = TrafficCounter()
    for i in range(31):  # 30 Hz for one second, 2000 bytes each
        counter.add('/detector/output', 2000, 100.0 + i / 30.0, 'rgbd_people_tracking/DetectionArray')
    traffic = TrafficCounter.from_json(counter.to_json())['/detector/output']
    assert abs(traffic.rate - 30.0) < 1e-6
    assert abs(traffic.bandwidth - 60000.0) < 1e-3
    table = table1_markdown({'qvga': {'/detector/output': traffic}})
    assert '| /detector/output | - | 0.060 | - | 2.0 kB | 30.0 | 30 |' in table


def test_table2_reports_drops_against_the_input():
    result = RateResult('nodelets qvga', 90, detector_frames=87, tracker_frames=87, per_sensor={'camera': 87},
                        latency_ms=[10.0, 12.0, 30.0])
    assert abs(result.fps(result.detector_frames) - 29.0) < 1e-9
    table = table2_markdown({('nodelets', 'qvga'): result})
    assert '| QVGA | nodelets | 90 frames at 30 Hz | 29.0 | 3 | 29.0 | 12 / 28 | 24.8 |' in table


def test_screenshot_check_sees_a_track_colour_and_not_its_neighbours():
    image = np.full((50, 50, 3), 48, dtype=np.uint8)  # rviz's background
    image[10:20, 10:20] = colour_for_id(1)
    assert colour_pixels(image, colour_for_id(1)) == 100
    assert all(colour_pixels(image, colour_for_id(i)) == 0 for i in range(2, 12))
