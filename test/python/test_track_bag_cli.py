"""`track_bag --set STAGE.KEY=VALUE`: a setting the tool would not use (a typo, an unknown stage) or
a value it would not take (not a number, out of range) stops the run with exit 2 and names it, instead
of running with the default as if the user had not asked. The checks happen before the bag is read,
so an empty file stands in for the bag."""
import subprocess

import pytest

from ros_graph_support import require_ros_graph


def track_bag(tmp_path, setting):
    require_ros_graph()
    bag = tmp_path / 'empty.bag'
    bag.write_bytes(b'')
    return subprocess.run(['rosrun', 'rgbd_people_tracking', 'track_bag', str(bag), '--out',
                           str(tmp_path / 'out.tracks.txt'), '--set', setting],
                          capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize('setting, named', [
    ('tracker.no_such_key=1', 'tracker.no_such_key: no such parameter in tracker'),
    ('tracker.delet_after=1', 'tracker.delet_after: no such parameter'),
    ('tracker.delete_after=abc', 'tracker.delete_after=abc: not a valid value'),
    ('tracker.delete_after=1e9', 'tracker.delete_after=1e9 was refused'),
    ('people_detector.confidence_threshold=[1,2]', 'people_detector.confidence_threshold=[1,2]: not a valid value'),
    ('trackr.delete_after=1', 'trackr.delete_after: no such stage'),
    # one voxel size for the detection module: the detector takes voxel_filter.voxel_size
    ('people_detector.voxel_size=0.08', 'people_detector.voxel_size: no such parameter'),
])
def test_bad_setting_exits_2_naming_it(tmp_path, setting, named):
    result = track_bag(tmp_path, setting)
    assert result.returncode == 2, result.stderr
    assert named in result.stderr
    assert not (tmp_path / 'out.tracks.txt').exists()


@pytest.mark.parametrize('setting', ['tracker.delete_after=6', 'voxel_filter.voxel_size=0.08'])
def test_good_setting_gets_past_the_checks(tmp_path, setting):
    # A valid setting is accepted: the run goes on to open the bag, which is not one (exit 1).
    result = track_bag(tmp_path, setting)
    assert result.returncode == 1, result.stderr
    assert 'cannot open bag' in result.stderr
    assert '--set' not in result.stderr
