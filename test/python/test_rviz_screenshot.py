"""config/tracking.rviz on a playing bag: rviz runs under Xvfb with the tracking graph while the
ci_short scenario plays, and a screenshot of it must show every current track's colour
(colorForId: cylinder, id label, trail, box in the image panel), none of which is on screen before
the bag plays. The screenshots are kept in $RGBD_PT_ARTIFACTS (default artifacts/) as
rviz_tracking.png and rviz_before.png.
"""
import shutil
import time

import pytest

from ros_graph_support import REPO, artifacts_dir, require_ros_graph

from rgbd_people_tracking_tooling.architecture.recorded_output import TRACKS_TOPIC
from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
from rgbd_people_tracking_tooling.architecture.screenshots import VirtualDisplay, colour_for_id, colour_pixels, read_rgb
from rgbd_people_tracking_tooling.harness.evaluate import make_typestore, open_bag

MIN_PIXELS_PER_TRACK = 30
RVIZ_TOPICS = ['/camera/depth_registered/points', '/camera/voxel_grid/output', '/tracker/markers', '/tracker/image']


def last_track_ids(bag_path):
    store = make_typestore()
    with open_bag(bag_path) as reader:
        last = None
        for connection, _, raw in reader.messages():
            if connection.topic == TRACKS_TOPIC:
                last = store.deserialize_ros1(raw, connection.msgtype)
    return sorted(int(t.id) for t in last.tracks) if last is not None else []


def test_rviz_shows_the_tracks_in_their_colours(tmp_path):
    require_ros_graph()
    for tool in ('Xvfb', 'rviz', '/usr/bin/import'):
        if shutil.which(tool) is None:
            pytest.skip(f'{tool} is not installed (xvfb, rviz, imagemagick)')
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    scenario = rendered_scenario('ci_short')
    before, after = tmp_path / 'rviz_before.png', tmp_path / 'rviz_tracking.png'
    with RosSession(tmp_path) as ros:
        display = VirtualDisplay(ros.processes)
        graph = ros.launch('graph', 'tracking.launch', {'use_sim_time': 'true', 'output': 'screen'})
        ros.wait_for_subscriptions(['/detector/output', '/camera/voxel_grid/output'], watch=[graph])
        rviz = ros.start('rviz', ['rviz', '-d', REPO / 'config' / 'tracking.rviz'],
                         env=ros.env(extra={'DISPLAY': display.display, 'LIBGL_ALWAYS_SOFTWARE': '1'}))
        ros.wait_for_subscriptions(RVIZ_TOPICS, timeout=60.0, watch=[graph, rviz])
        ros.record('recorder', [TRACKS_TOPIC], tmp_path / 'tracks.bag')
        time.sleep(2.0)  # rviz draws its first frames
        display.screenshot(ros.processes, before, 'screenshot_before')
        ros.play(scenario.bag, rate=0.5)
        time.sleep(2.0)  # the last markers and image are drawn
        display.screenshot(ros.processes, after, 'screenshot_after')
        ros.stop_recorders()
    for shot in (before, after):
        shutil.copy(shot, artifacts_dir() / shot.name)

    ids = last_track_ids(tmp_path / 'tracks.bag')
    assert ids, 'the tracker had no track at the end of the bag'
    empty, shown = read_rgb(before), read_rgb(after)
    counts = {i: (colour_pixels(empty, colour_for_id(i)), colour_pixels(shown, colour_for_id(i))) for i in ids}
    report = ', '.join(f'id {i} {colour_for_id(i)}: {b} px before, {a} px after' for i, (b, a) in counts.items())
    print(report)
    for track_id, (pixels_before, pixels_after) in counts.items():
        assert pixels_after >= MIN_PIXELS_PER_TRACK, f'track {track_id} not visible in {after}: {report}'
        assert pixels_before < MIN_PIXELS_PER_TRACK / 3, f'colour of {track_id} on screen before any track: {report}'
