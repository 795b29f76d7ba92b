"""The package's file writers (record_tracks, the evaluator's tracks files, ground_initialization's
plane) never write through a symbolic link someone planted at the temporary's name or at the final
name - these nodes often run as root - and say which path they refused.

The C++ side (the same rules in common/atomic_file.h) is checked by the gtest
test_ground_plane_estimator (SymlinkAt...) and, through the running node, by the last test here.
"""
import os
import re

import pytest

from rgbd_people_tracking_tooling import atomic_files
from rgbd_people_tracking_tooling.harness import mot_files
from rgbd_people_tracking_tooling.harness.tracks_recorder_node import TracksRecorder

ROW = mot_files.MotRow(frame=1, id=4, bb_left=10.0, bb_top=20.0, bb_width=30.0, bb_height=90.0,
                       visibility=1.5, x=2.0, y=0.5, z=0.0)


@pytest.fixture
def victim(tmp_path):
    """A file a planted link points at, e.g. /etc/shadow on a robot."""
    path = tmp_path / 'victim.conf'
    path.write_text('precious\n')
    return path


def recorder_with_one_row(tmp_path):
    frames = tmp_path / 'scene.frames.txt'
    mot_files.write_frames_file(frames, [mot_files.FrameStamp(1, 'camera', 1_000_000_000)])
    recorder = TracksRecorder(frames)
    recorder.rows[(ROW.frame, ROW.id)] = ROW
    return recorder


def test_record_tracks_ignores_a_link_at_its_old_temporary_name(tmp_path, victim):
    target = tmp_path / 'live.tracks.txt'
    os.symlink(victim, f'{target}.part')  # the name it used to write first
    recorder_with_one_row(tmp_path).write(target)
    assert victim.read_text() == 'precious\n'
    assert mot_files.read_tracks(target) == [ROW]
    assert os.path.islink(f'{target}.part'), 'someone else\'s link is left alone'


def test_a_link_at_the_temporary_name_actually_chosen_is_not_followed(tmp_path, victim, monkeypatch):
    """The first temporary name tried is taken by a planted link: it is not opened, another is used."""
    target = tmp_path / 'live.tracks.txt'
    planted = tmp_path / f'.{target.name}.planted.part'
    os.symlink(victim, planted)
    candidates = iter(['planted', 'fresh0', 'fresh1'])
    monkeypatch.setattr(atomic_files.tempfile, '_get_candidate_names', lambda: candidates)
    mot_files.write_mot_file(target, [ROW])
    assert victim.read_text() == 'precious\n'
    assert os.path.islink(planted)
    assert mot_files.read_tracks(target) == [ROW]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([planted.name, target.name, victim.name]), \
        'no temporary left behind'


def test_a_link_at_the_final_name_is_refused_naming_it(tmp_path, victim):
    target = tmp_path / 'live.tracks.txt'
    os.symlink(victim, target)
    with pytest.raises(atomic_files.UnsafeTargetError, match=re.escape(f'{target}: it is a symbolic link')):
        recorder_with_one_row(tmp_path).write(target)
    assert victim.read_text() == 'precious\n'
    assert os.path.islink(target)


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / 'live.tracks.txt'
    mot_files.write_mot_file(target, [ROW])
    before = target.read_text()
    with pytest.raises(RuntimeError):
        with atomic_files.atomic_output(target) as stream:
            stream.write('half a line')
            raise RuntimeError('disk full')
    assert target.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == [target.name]


def test_written_files_get_the_usual_permissions(tmp_path):
    target = tmp_path / 'plain.txt'
    atomic_files.write_text_atomically(target, 'x\n')
    umask = os.umask(0o022)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask


def ros_ready():
    from ros_graph_support import require_ros_graph
    require_ros_graph()


def test_ground_initialization_refuses_a_link_at_its_output_file(tmp_path, victim):
    """The node itself: a plane from a file, saved to ~output_file, which is a planted link."""
    ros_ready()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    source = tmp_path / 'floor.yaml'
    source.write_text('ground_plane: [0, -1, 0, 1.2]\nframe_id: camera_rgb_optical_frame\n')
    output = tmp_path / 'saved.yaml'
    os.symlink(victim, output)
    with RosSession(tmp_path / 'session') as ros:
        code = ros.run('ground_initialization', ['rosrun', 'rgbd_people_tracking', 'ground_initialization',
                                                 '_mode:=file', f'_input_file:={source}', f'_output_file:={output}',
                                                 '_wait_for_subscribers:=0'], timeout=30.0)
        log = (ros.processes.log_dir / 'ground_initialization.log').read_text(errors='replace')
    assert code == 0, log
    assert f'refusing to write {output}: it is a symbolic link' in log
    assert victim.read_text() == 'precious\n'
    assert os.path.islink(output)
