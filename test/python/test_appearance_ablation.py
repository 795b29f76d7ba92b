"""The appearance term of the association at work on the rendered ablation cases: `crossing` (two
people meet behind a cabinet and turn back) and `side_by_side` (two people walking together swap
lanes behind it). Motion alone hands each track to the other person when they come out; with the
online AdaBoost colour classifiers every identity is kept. Runs the offline `track_bag` (the
nodelets' detector and tracker code) on the rendered bags, as `benchmark_accuracy` does."""
import subprocess

import pytest

from ros_graph_support import require_ros_graph

from rgbd_people_tracking_tooling.harness import clear_mot, mot_files
from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario


def switches_and_mota(scenario, tracks_file, settings):
    command = ['rosrun', 'rgbd_people_tracking', 'track_bag', str(scenario.bag), '--out', str(tracks_file), '--quiet']
    for setting in settings:
        command += ['--set', setting]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, timeout=300)
    result = clear_mot.evaluate_sequence(mot_files.read_ground_truth(scenario.ground_truth),
                                         mot_files.read_tracks(tracks_file),
                                         frames=[f.frame for f in mot_files.read_frames_file(scenario.frames)])
    return result.num_switches, result.mota


@pytest.mark.parametrize('name', ['crossing', 'side_by_side'])
def test_appearance_keeps_the_identities_that_motion_alone_swaps(name, tmp_path):
    require_ros_graph()
    scenario = rendered_scenario(name)
    motion_switches, motion_mota = switches_and_mota(scenario, tmp_path / 'motion.tracks.txt',
                                                     ['tracker.appearance_weight=0'])
    switches, mota = switches_and_mota(scenario, tmp_path / 'all.tracks.txt', [])
    assert motion_switches >= 2, (f'{name}: motion alone no longer swaps the two people ({motion_switches} '
                                  'switches): the case does not test the appearance term any more')
    assert switches == 0, f'{name}: {switches} ID switches with the appearance term'
    assert mota > 0.9 and mota >= motion_mota
