"""Close range (issue 13) on the renderer's people, through the offline `track_bag` (the nodelets'
detector and tracker code): a person standing still in front of a camera on the front of a base,
the head above the view, is a truncated detection in every frame and one track.

The rendered person has a neck and a collar at the top border, which the primitive bodies of the
gtest (test_truncated_person_check) lack: there the top voxels' centroids can lie more than half a
voxel below the top row, and a person standing 1.3 m away was lost for seconds in a generated
close-range tuning scene (seed 3000) until "touches the top border" counted the whole cell."""
import math
import subprocess

import pytest
import yaml

from ros_graph_support import require_ros_graph

from rgbd_people_tracking_tooling.harness import mot_files
from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario

FRAMES = 30
# The scene of generated seed 3000's first person (a tuning seed), standing for the whole sequence.
PERSON = {'id': 1, 'height': 1.88, 'build': 1.11, 'shirt': 'purple', 'trousers': 'beige', 'skin': 'skin_medium',
          'hair': 'hair_blond', 'sleeves': 'short'}


def standing_scene(path, at, facing):
    scene = {'name': path.stem, 'seed': 3000, 'frames': FRAMES, 'rate': 15.0, 'depth_resolution': 'qvga',
             'room': {'x': [-3.0, 9.6], 'y': [-4.1, 4.1], 'height': 2.63},
             'sensors': [{'name': 'camera', 'mount': [0.15, 0.0, 1.15], 'tilt': 1.1}],
             'robot': {'pose': [0.0, 0.0, 0.0]},
             'people': [dict(PERSON, facing=facing, path=[{'at': list(at), 'wait': 60.0}])]}
    path.write_text(yaml.safe_dump(scene, sort_keys=False))
    return path


@pytest.mark.parametrize('at, facing', [((1.48, -0.11), 270), ((1.35, 0.1), 180), ((1.2, 0.0), 270)],
                         ids=['side_on_1.33m', 'facing_away_1.2m', 'side_on_1.05m'])
def test_a_person_standing_close_with_the_head_out_of_view_is_detected_in_every_frame(at, facing, tmp_path):
    require_ros_graph()
    scenario = rendered_scenario(str(standing_scene(tmp_path / f'{tmp_path.name}.yaml', at, facing)))
    ground_truth = mot_files.read_ground_truth(scenario.ground_truth)
    assert ground_truth and all(row.bb_top < 1.0 for row in ground_truth), 'the head must be out of view'
    detections_file, tracks_file = tmp_path / 'detections.txt', tmp_path / 'tracks.txt'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'track_bag', str(scenario.bag), '--out', str(tracks_file),
                    '--detections', str(detections_file), '--quiet'], check=True, timeout=300)
    near = {}
    for line in detections_file.read_text().split():
        frame, x, y = line.split(',')[:3]
        if math.hypot(float(x) - at[0], float(y) - at[1]) < 0.2:
            near[int(frame)] = line
    missing = sorted(set(range(1, FRAMES + 1)) - set(near))
    assert not missing, f'no detection within 0.2 m of the person in frames {missing}'
    track_ids = {int(line.split(',')[1]) for line in tracks_file.read_text().split()}
    assert len(track_ids) == 1, f'tracks {sorted(track_ids)} for one person standing still'
