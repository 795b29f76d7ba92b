"""Track start, confirmation and update from the evidence over several frames (tracker.h,
"Evidence"), end to end through the offline `track_bag` (the nodelets' detector and tracker code):

- the real Kinect frame five_people.pcd played 30 times ends with exactly its 5 people confirmed,
  with OpenCV's HOG and with PCL's SVM (the old one-frame start rule tracked 3 and 2 of them);
- a rendered furnished room without people (cabinets, boxes, coats on racks), 300 frames: no track;
- a rendered room where people walk past and behind cabinets and a coat rack: no track on the
  furniture and no identity switch, also when the detector publishes the furniture's candidates
  (its threshold lowered below their scores, as another renderer's cabinets score just above it).

empty_room.yaml and furniture.yaml are evaluation scenes: no parameter was tuned on them (the
evidence scales and bounds come from five_people.pcd and tuning_furniture.yaml)."""
import math
import os
import subprocess
from pathlib import Path

import pytest

from ros_graph_support import require_ros_graph

from rgbd_people_tracking_tooling.harness import clear_mot, mot_files
from rgbd_people_tracking_tooling.harness.scenario import load_scenario
from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario

SHARED = Path(os.environ.get('RGBD_PT_SHARED_DATA', Path(__file__).resolve().parents[3] / 'shared' / 'data'))
FIVE_PEOPLE = SHARED / 'five_people.pcd'
PCL_SVM = SHARED / 'trainedLinearSVMForPeopleDetectionWithHOG.yaml'
FIVE_PEOPLE_GROUND = '-0.0103586,0.997011,0.0765573,-1.26614'
CLASSIFIERS = {'opencv_hog': [], 'pcl_svm': ['--svm', str(PCL_SVM)]}
FURNITURE_DISTANCE = 0.5   # m from a piece of furniture's footprint: a track there is on it
PERSON_DISTANCE = 0.5      # m: a track this close to a person is that person's (maybe a poor box)


def require(path):
    if not path.is_file():
        pytest.skip(f'{path} is missing (the shared data directory)')


def track_bag(bag, tracks_file, options=()):
    command = ['rosrun', 'rgbd_people_tracking', 'track_bag', str(bag), '--out', str(tracks_file), '--quiet']
    subprocess.run(command + list(options), check=True, stdout=subprocess.DEVNULL, timeout=300)
    return mot_files.read_tracks(tracks_file)


def classifier_options(name):
    if name == 'pcl_svm':
        require(PCL_SVM)
    return CLASSIFIERS[name]


def distance_to_footprint(obstacle, x, y):
    """Distance (m) from a floor point to an obstacle's footprint (a point for poles and racks)."""
    c, s = math.cos(math.radians(obstacle.yaw)), math.sin(math.radians(obstacle.yaw))
    dx, dy = x - obstacle.x, y - obstacle.y
    along, across = c * dx + s * dy, -s * dx + c * dy
    has_footprint = obstacle.size and len(obstacle.size) >= 2 and obstacle.type != 'whiteboard'
    half_x, half_y = (obstacle.size[0] / 2, obstacle.size[1] / 2) if has_footprint else (0.0, 0.0)
    return math.hypot(max(abs(along) - half_x, 0.0), max(abs(across) - half_y, 0.0))


def tracks_on_furniture(scenario_name, ground_truth, tracks):
    """(frame, track id) of every track box that is a false positive on the furniture: not matched
    to a person, nobody within PERSON_DISTANCE, a piece of furniture within FURNITURE_DISTANCE."""
    obstacles = load_scenario(scenario_name).obstacles
    result = clear_mot.evaluate_sequence(ground_truth, tracks)
    matched = {(m.frame, m.track_id) for m in result.matches} | set(result.ignored_tracks)
    people = mot_files.rows_by_frame(ground_truth)
    on_furniture = []
    for t in tracks:
        if (t.frame, t.id) in matched:
            continue
        if any(math.hypot(t.x - p.x, t.y - p.y) < PERSON_DISTANCE for p in people.get(t.frame, [])):
            continue
        if any(distance_to_footprint(o, t.x, t.y) < FURNITURE_DISTANCE for o in obstacles):
            on_furniture.append((t.frame, t.id))
    return on_furniture, result


@pytest.mark.parametrize('classifier', sorted(CLASSIFIERS))
def test_five_real_people_played_30_frames_end_with_five_confirmed_tracks(classifier, tmp_path):
    require_ros_graph()
    require(FIVE_PEOPLE)
    options = classifier_options(classifier)
    bag = tmp_path / 'five30.bag'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'pcd_to_bag', str(FIVE_PEOPLE), str(bag),
                    '--ground', FIVE_PEOPLE_GROUND, '--frames', '30'], check=True, stdout=subprocess.DEVNULL,
                   timeout=120)
    tracks = track_bag(bag, tmp_path / 'five30.tracks.txt', options)
    last_frame = max(t.frame for t in tracks)
    assert last_frame == 30
    confirmed_at_the_end = {t.id for t in tracks if t.frame == last_frame}
    assert len(confirmed_at_the_end) == 5, (f'{classifier}: {len(confirmed_at_the_end)} confirmed tracks at frame 30, '
                                            'expected the 5 people')
    assert len({t.id for t in tracks}) == 5, f'{classifier}: more than one track for a person'


@pytest.mark.parametrize('classifier', sorted(CLASSIFIERS))
def test_a_furnished_room_without_people_gives_no_track(classifier, tmp_path):
    require_ros_graph()
    options = classifier_options(classifier)
    scenario = rendered_scenario('empty_room')
    assert len(mot_files.read_frames_file(scenario.frames)) == 300
    tracks = track_bag(scenario.bag, tmp_path / 'empty_room.tracks.txt', options)
    ids = sorted({t.id for t in tracks})
    assert not tracks, f'{classifier}: {len(tracks)} track boxes in a room without people, ids {ids}'


@pytest.mark.parametrize('classifier, detector_settings', [
    ('opencv_hog', []),
    ('pcl_svm', []),
    # Furniture candidates published (OpenCV scores them up to -1.1): they reach the tracker, as the
    # cabinets of other renderers do, whose sides score just above the threshold.
    ('opencv_hog', ['--set', 'people_detector.confidence_threshold=-2.0']),
])
def test_people_walking_past_furniture_leave_no_track_on_it_and_keep_their_ids(classifier, detector_settings,
                                                                               tmp_path):
    require_ros_graph()
    options = classifier_options(classifier) + detector_settings
    scenario = rendered_scenario('furniture')
    ground_truth = mot_files.read_ground_truth(scenario.ground_truth)
    tracks = track_bag(scenario.bag, tmp_path / 'furniture.tracks.txt', options)
    on_furniture, result = tracks_on_furniture('furniture', ground_truth, tracks)
    assert not on_furniture, f'{classifier} {detector_settings}: tracks on furniture (frame, id): {on_furniture[:20]}'
    assert result.num_switches == 0, f'{classifier} {detector_settings}: {result.num_switches} identity switches'
    # The three people are tracked (not just no tracks at all).
    assert result.num_gt_tracks == 3 and result.mota > 0.9, f'{classifier} {detector_settings}: MOTA {result.mota:.3f}'
