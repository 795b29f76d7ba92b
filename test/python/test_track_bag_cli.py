"""`track_bag --set STAGE.KEY=VALUE`: a setting the tool would not use (a typo, an unknown stage) or
a value it would not take (not a number, out of range) stops the run with exit 2 and names it, instead
of running with the default as if the user had not asked. The checks happen before the bag is read,
so an empty file stands in for the bag. And the tracks file it writes is byte for byte what the
Python writer (harness/mot_files.py) writes for the same rows."""
import os
import subprocess
from pathlib import Path

import pytest

from ros_graph_support import require_ros_graph

from rgbd_people_tracking_tooling.harness import mot_files

SHARED = Path(os.environ.get('RGBD_PT_SHARED_DATA', Path(__file__).resolve().parents[3] / 'shared' / 'data'))
FIVE_PEOPLE_GROUND = '-0.0103586,0.997011,0.0765573,-1.26614'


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


def test_the_tracks_file_is_what_the_python_writer_writes(tmp_path):
    """One tracks-file rule (frame_pipeline.h tracksFileRows, harness/mot_files.py): the rows
    track_bag writes, read and written again by mot_files, are the same bytes."""
    require_ros_graph()
    five_people = SHARED / 'five_people.pcd'
    if not five_people.is_file():
        pytest.skip(f'{five_people} is missing (the shared data directory)')
    bag = tmp_path / 'five10.bag'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'pcd_to_bag', str(five_people), str(bag),
                    '--ground', FIVE_PEOPLE_GROUND, '--frames', '10'], check=True, stdout=subprocess.DEVNULL,
                   timeout=120)
    written = tmp_path / 'five10.tracks.txt'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'track_bag', str(bag), '--out', str(written), '--quiet'],
                   check=True, stdout=subprocess.DEVNULL, timeout=120)
    rows = mot_files.read_tracks(written)
    assert len({row.id for row in rows}) == 5, 'the five people are not all tracked: nothing much to compare'
    rewritten = tmp_path / 'rewritten.tracks.txt'
    mot_files.write_mot_file(rewritten, rows)
    assert written.read_bytes() == rewritten.read_bytes()
