"""evaluate_tracks: the printed table, the pictures, metrics.json, and reading tracker bags."""
import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rgbd_people_tracking_tooling.harness import clear_mot, evaluate, mot_files, plots
from rgbd_people_tracking_tooling.harness.mot_files import FrameStamp, MotRow

pytest.importorskip('rosbags')
cv2 = pytest.importorskip('cv2')

REPO = Path(__file__).resolve().parents[2]
T0_NS = 1_700_000_000_000_000_000
FRAME_NS = 33_333_333
WIDTH, HEIGHT = 160, 120


def walker(frame, person):
    """Person 1 walks right, person 2 left; boxes in a 160x120 image, floor points in metres."""
    left = 10 + 4 * frame if person == 1 else 120 - 4 * frame
    return MotRow(frame, person, float(left), 20.0, 20.0, 60.0, 1.0, 0.1 * frame, float(person), 0.0)


def scenario(num_frames=10):
    ground_truth = [walker(f, p) for f in range(1, num_frames + 1) for p in (1, 2)]
    # The tracker: person 2 missed in frame 3, an extra box in frame 5, person 1 relabelled from frame 7.
    tracks = [MotRow(r.frame, 11 if (r.id == 1 and r.frame >= 7) else r.id, *r.box, 0.5, r.x + 0.1, r.y, r.z)
              for r in ground_truth if not (r.id == 2 and r.frame == 3)]
    tracks.append(MotRow(5, 9, 70.0, 80.0, 15.0, 30.0, 0.1, 3.0, 3.0, 0.0))
    return ground_truth, tracks


def write_scenario(folder, name, num_frames=10):
    ground_truth, tracks = scenario(num_frames)
    mot_files.write_mot_file(folder / f'{name}.gt.txt', ground_truth)
    mot_files.write_mot_file(folder / f'{name}.tracks.txt', tracks)
    return folder / f'{name}.gt.txt', folder / f'{name}.tracks.txt'


def run_main(argv, capsys):
    code = evaluate.main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def table_rows(text):
    return {cells[0]: cells[1:] for cells in
            ([c.strip() for c in line.strip('|').split('|')] for line in text.splitlines() if line.startswith('| '))}


def test_table_and_pictures_of_one_sequence(tmp_path, capsys):
    gt_path, tracks_path = write_scenario(tmp_path, 'corridor')
    code, out, _ = run_main([gt_path, tracks_path, '--out', tmp_path / 'out'], capsys)
    assert code == 0
    rows = table_rows(out)
    assert rows['sequence'] == ['MOTP %', 'MOTA %', 'FP %', 'FN %', 'ID sw', 'IDF1 %', '3D err (m)', 'GT',
                                'GT tracks', 'frames']
    # 20 people: 1 miss, 1 false positive, 1 ID switch -> MOTA 85 %; FP 5 %, FN 5 %.
    # IDF1: person 1 keeps track 1 for 6 of its 10 frames, person 2 track 2 for 9: 2 * 15 / (20 + 20).
    assert rows['corridor'] == ['100.0', '85.0', '5.0', '5.0', '1', '75.0', '0.100', '20', '2', '10']
    assert 'total' not in rows
    for picture in ('corridor_trajectories.png', 'corridor_errors.png'):
        image = cv2.imread(str(tmp_path / 'out' / picture))
        assert image is not None and image.shape[0] > 300 and image.shape[1] > 600 and image.std() > 5
    report = json.loads((tmp_path / 'out' / 'metrics.json').read_text())
    sequence = report['sequences'][0]
    assert (sequence['num_misses'], sequence['num_false_positives'], sequence['num_switches']) == (1, 1, 1)
    assert sequence['mota'] == pytest.approx(0.85) and sequence['per_frame']['num_misses'][2] == 1
    assert report['parameters'] == {'iou_threshold': 0.5, 'min_visibility': 0.25}


def test_several_sequences_get_a_total_row(tmp_path, capsys):
    first = write_scenario(tmp_path, 'simple')
    second = write_scenario(tmp_path, 'complex', num_frames=5)
    code, out, _ = run_main(['--pair', *first, '--pair', *second], capsys)
    assert code == 0
    rows = table_rows(out)
    assert list(rows) == ['sequence', 'simple', 'complex', 'total']
    # complex (5 frames): 10 people, a miss and a false positive, no switch -> MOTA 80 %.
    assert rows['complex'][1] == '80.0'
    assert rows['total'][1] == f'{100 * (1 - 5 / 30):.1f}' and rows['total'][-3:] == ['30', '4', '15']


def test_malformed_tracks_file_is_an_error_naming_file_and_line(tmp_path, capsys):
    gt_path, tracks_path = write_scenario(tmp_path, 'broken')
    lines = tracks_path.read_text().splitlines()
    lines[3] = '2,1,10,20,30'
    tracks_path.write_text('\n'.join(lines) + '\n')
    code, out, err = run_main([gt_path, tracks_path], capsys)
    assert code == 2 and out == ''
    assert f'{tracks_path}, line 4: expected 10 comma-separated columns' in err


def test_missing_file_is_an_error_not_a_traceback(tmp_path, capsys):
    code, _, err = run_main([tmp_path / 'none.gt.txt', tmp_path / 'none.tracks.txt'], capsys)
    assert code == 2 and 'none.gt.txt' in err and 'Traceback' not in err


def test_script_runs_as_a_command(tmp_path):
    gt_path, tracks_path = write_scenario(tmp_path, 'shim')
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO / 'src'), os.environ.get('PYTHONPATH', '')]))
    evaluate_tracks = REPO / 'test' / 'tooling' / 'scripts' / 'evaluate_tracks'
    completed = subprocess.run([sys.executable, str(evaluate_tracks), str(gt_path),
                                str(tracks_path), '--name', 'renamed'], capture_output=True, text=True,
                               env=environment, timeout=60, check=False)
    assert completed.returncode == 0, completed.stderr
    assert '| renamed | 100.0 | 85.0 |' in completed.stdout


# --- bags ------------------------------------------------------------------------------------------

def _stamp(store, stamp_ns):
    return store.types['builtin_interfaces/msg/Time'](sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)


def _header(store, stamp_ns, frame_id):
    return store.types['std_msgs/msg/Header'](seq=0, stamp=_stamp(store, stamp_ns), frame_id=frame_id)


def _track(store, row, state=1, has_box=True, sensor_frame='camera_rgb_optical_frame'):
    types = store.types
    box = types['sensor_msgs/msg/RegionOfInterest'](x_offset=int(row.bb_left), y_offset=int(row.bb_top),
                                                    height=int(row.bb_height), width=int(row.bb_width),
                                                    do_rectify=False)
    return types['rgbd_people_tracking/msg/Track'](
        id=row.id, state=state, position=types['geometry_msgs/msg/Point'](x=row.x, y=row.y, z=row.z),
        velocity=types['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0), covariance=np.zeros(16),
        height=1.7, age=1.0, time_since_detection=0.0, confidence=row.visibility, has_box=has_box, truncated=False,
        box_predicted=False,
        sensor_frame=sensor_frame, box=box)


def odd_row(track_id):
    return MotRow(2, track_id, 0.0, 0.0, 10.0, 10.0, 0.0, 0.0, 0.0, 0.0)


def write_tracker_bag(path, tracks_by_frame, stamps, md5sum=None):
    """A bag of TrackArray on /tracker/results, one message per frame stamp, plus odd entries."""
    from rosbags.rosbag1 import Writer
    store = evaluate.make_typestore()
    array_type = 'rgbd_people_tracking/msg/TrackArray'
    with Writer(path) as writer:
        definition = store.generate_msgdef(array_type)[0] if md5sum else None
        connection = writer.add_connection('/tracker/results', array_type, typestore=store, msgdef=definition,
                                           md5sum=md5sum)
        for stamp in stamps:
            tracks = [_track(store, row) for row in tracks_by_frame.get(stamp.frame, [])]
            if stamp.frame == 2:
                tracks += [_track(store, odd_row(50), state=2, has_box=False),  # occluded: no box
                           _track(store, odd_row(51), state=0),  # NEW: not yet confirmed
                           _track(store, odd_row(52), sensor_frame='other_cam_rgb_optical_frame')]  # unknown sensor
            message = store.types[array_type](header=_header(store, stamp.stamp_ns, 'odom'), tracks=tracks)
            writer.write(connection, stamp.stamp_ns, store.serialize_ros1(message, array_type))
        # A message at a stamp that is no frame's.
        stray = store.types[array_type](header=_header(store, stamps[-1].stamp_ns + FRAME_NS // 2, 'odom'),
                                        tracks=[_track(store, odd_row(60))])
        writer.write(connection, stamps[-1].stamp_ns + FRAME_NS // 2, store.serialize_ros1(stray, array_type))


def write_image_bag(path, stamps, ground_truth):
    """RGB frames on /camera/rgb/image_color: dark background, a light rectangle per person."""
    from rosbags.rosbag1 import Writer
    store = evaluate.make_typestore()
    image_type = 'sensor_msgs/msg/Image'
    with Writer(path) as writer:
        connection = writer.add_connection('/camera/rgb/image_color', image_type, typestore=store)
        for stamp in stamps:
            pixels = np.full((HEIGHT, WIDTH, 3), (40, 60, 80), np.uint8)  # RGB
            for row in ground_truth:
                if row.frame == stamp.frame:
                    top, left = int(row.bb_top), int(row.bb_left)
                    pixels[top:top + int(row.bb_height), left:left + int(row.bb_width)] = (200, 180, 160)
            message = store.types[image_type](
                header=_header(store, stamp.stamp_ns, 'camera_rgb_optical_frame'), height=HEIGHT, width=WIDTH,
                encoding='rgb8', is_bigendian=0, step=3 * WIDTH, data=pixels.reshape(-1))
            writer.write(connection, stamp.stamp_ns, store.serialize_ros1(message, image_type))


def frame_stamps(num_frames):
    return [FrameStamp(f, 'camera', T0_NS + (f - 1) * FRAME_NS) for f in range(1, num_frames + 1)]


@pytest.fixture
def recorded_run(tmp_path):
    """NAME.gt.txt, NAME.frames.txt, the scenario bag with images and a bag of the tracker's output."""
    ground_truth, tracks = scenario()
    stamps = frame_stamps(10)
    mot_files.write_mot_file(tmp_path / 'run.gt.txt', ground_truth)
    mot_files.write_frames_file(tmp_path / 'run.frames.txt', stamps)
    by_frame = mot_files.rows_by_frame(tracks)
    write_tracker_bag(tmp_path / 'tracker.bag', by_frame, stamps)
    write_image_bag(tmp_path / 'run.bag', stamps, ground_truth)
    return tmp_path, ground_truth, tracks


def test_tracks_from_bag_maps_stamps_and_sensors_to_frames(recorded_run):
    folder, _, tracks = recorded_run
    conversion = evaluate.tracks_from_bag(folder / 'tracker.bag', folder / 'run.frames.txt')
    assert conversion.rows == sorted(tracks, key=lambda r: (r.frame, r.id))
    assert conversion.num_messages == 11
    assert (conversion.skipped_without_box, conversion.skipped_new, conversion.skipped_unknown_frame) == (1, 1, 2)
    with_new = evaluate.tracks_from_bag(folder / 'tracker.bag', folder / 'run.frames.txt', include_new=True)
    assert (2, 51) in {(r.frame, r.id) for r in with_new.rows}


def test_convert_bag_to_tracks_file_writes_a_readable_file(recorded_run):
    folder, _, tracks = recorded_run
    evaluate.convert_bag_to_tracks_file(folder / 'tracker.bag', folder / 'run.frames.txt', folder / 'run.tracks.txt')
    assert mot_files.read_tracks(folder / 'run.tracks.txt') == sorted(tracks, key=lambda r: (r.frame, r.id))


def test_a_bag_with_another_track_definition_is_refused(tmp_path):
    write_tracker_bag(tmp_path / 'old.bag', {}, frame_stamps(2), md5sum='0' * 32)
    with pytest.raises(ValueError, match='another version of the message'):
        evaluate.tracks_from_bag(tmp_path / 'old.bag', frame_stamps(2))


def test_a_bag_without_the_topic_says_what_it_has(recorded_run):
    folder, _, _ = recorded_run
    with pytest.raises(ValueError, match=r"no topic /tracks; TrackArray topics in the bag: \['/tracker/results'\]"):
        evaluate.tracks_from_bag(folder / 'tracker.bag', folder / 'run.frames.txt', topic='/tracks')


def test_command_on_a_tracker_bag_with_a_contact_sheet(recorded_run, capsys):
    folder, _, _ = recorded_run
    code, out, err = run_main([folder / 'run.gt.txt', folder / 'tracker.bag', '--images', folder / 'run.bag',
                               '--out', folder / 'out'], capsys)
    assert code == 0, err
    assert table_rows(out)['run'][:5] == ['100.0', '85.0', '5.0', '5.0', '1']
    assert '11 TrackArray messages' in err
    assert mot_files.read_tracks(folder / 'out' / 'run.tracks.txt')
    sheet = cv2.imread(str(folder / 'out' / 'run_frames.png'))
    assert sheet is not None and sheet.shape[0] > 200 and sheet.shape[1] >= 4 * 300


def test_bag_images_by_frame_with_and_without_the_frames_file(recorded_run):
    folder, ground_truth, _ = recorded_run
    by_stamp = evaluate.BagImageSource(folder / 'run.bag', folder / 'run.frames.txt')
    by_order = evaluate.BagImageSource(folder / 'run.bag')
    by_order.preload([4, 7])
    for source in (by_stamp, by_order):
        image = source(4)
        assert image.shape == (HEIGHT, WIDTH, 3)
        person = next(r for r in ground_truth if r.frame == 4 and r.id == 1)
        assert image[int(person.bb_top) + 5, int(person.bb_left) + 5].tolist() == [160, 180, 200]  # BGR
        assert image[5, 5].tolist() == [80, 60, 40]
    assert by_stamp(99) is None


@pytest.mark.parametrize('sensor_frame, expected', [
    ('camera_rgb_optical_frame', 'camera'), ('/camera_rgb_optical_frame', 'camera'),
    ('camera_left_rgb_optical_frame', 'camera_left'), ('camera_left/rgb_optical_frame', 'camera_left'),
    ('cameras_rgb_optical_frame', None), ('', None),
])
def test_sensor_frame_to_namespace(sensor_frame, expected):
    assert evaluate.namespace_of_sensor_frame(sensor_frame, {'camera', 'camera_left'}) == expected


def test_evaluate_files_counts_the_frames_of_the_frames_file(tmp_path):
    gt_path, tracks_path = write_scenario(tmp_path, 'longer')
    mot_files.write_frames_file(tmp_path / 'longer.frames.txt', frame_stamps(12))  # 2 frames with nobody
    result = evaluate.evaluate_files(gt_path, tracks_path, frames_path=tmp_path / 'longer.frames.txt')
    assert (result.name, result.num_frames, result.num_gt) == ('longer', 12, 20)
    assert result.mota == pytest.approx(0.85)
    assert evaluate.evaluate_files(gt_path, tracks_path).num_frames == 10


def test_a_file_that_is_no_bag_is_an_error_naming_it(tmp_path, capsys):
    gt_path, _ = write_scenario(tmp_path, 'run')
    (tmp_path / 'broken.bag').write_bytes(b'not a bag at all')
    mot_files.write_frames_file(tmp_path / 'run.frames.txt', frame_stamps(10))
    code, _, err = run_main([gt_path, tmp_path / 'broken.bag'], capsys)
    assert code == 2 and f'{tmp_path / "broken.bag"}: not a readable ROS 1 bag' in err


def test_identity_timelines_mark_the_switches_of_each_variant(tmp_path):
    ground_truth, relabelled = scenario()
    kept = [MotRow(r.frame, r.id, *r.box, 0.5, r.x, r.y, r.z) for r in ground_truth]
    variants = [(label, tracks, clear_mot.evaluate_sequence(ground_truth, tracks))
                for label, tracks in (('relabelled', relabelled), ('kept', kept))]
    assert [result.num_switches for _, _, result in variants] == [1, 0]
    path = tmp_path / 'timelines.png'
    plots.save_identity_timelines(path, ground_truth, variants, title='two people')
    image = cv2.imread(str(path))
    assert image is not None and image.shape[1] >= 1000 and image.std() > 5
    # The switch is a black cross: the same panel without the switch in the matches has fewer black pixels.
    label, tracks, result = variants[0]
    unmarked = dataclasses.replace(result, matches=[dataclasses.replace(m, is_switch=False) for m in result.matches])
    black = []
    for name, shown in (('marked', result), ('unmarked', unmarked)):
        plots.save_identity_timelines(tmp_path / f'{name}.png', ground_truth, [(label, tracks, shown)])
        black.append(int((cv2.imread(str(tmp_path / f'{name}.png')).max(axis=2) < 40).sum()))
    assert black[0] > black[1] + 20
