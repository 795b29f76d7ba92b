"""Generated scenes (harness/scenario_generator.py): reproducible from their seed, valid scenarios,
tuning and evaluation seeds kept apart, the cases the built-in scenarios lack (people entering and
leaving through the image border, furniture near paths; in the close-range family people walking up
to a front camera, passing beside it, standing in front of it, side by side, and the robot driving
off behind one of them) present, and the pipeline tracks people in them (tuning seeds, never an
evaluation one)."""
import math
import subprocess

from ros_graph_support import require_ros_graph

from rgbd_people_tracking_tooling.harness import clear_mot, mot_files
from rgbd_people_tracking_tooling.harness.scenario import load_scenario, parse_scenario
from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
from rgbd_people_tracking_tooling.harness.scenario_generator import (
    BODY_HALF_DEPTH, CAMERA_AHEAD, CLOSE_RANGE_EVALUATION_SEEDS, CLOSE_RANGE_TUNING_SEEDS, EVALUATION_SEEDS, HALF_FOV,
    TUNING_SEEDS, generate_scenario, generated_scenario_file)

ALL_SEEDS = TUNING_SEEDS + EVALUATION_SEEDS
CLOSE_RANGE_SEEDS = CLOSE_RANGE_TUNING_SEEDS + CLOSE_RANGE_EVALUATION_SEEDS


def outside_view(point):
    x, y = point
    return abs(y) > x * math.tan(HALF_FOV)


def waypoints(person):
    return [p['at'] if isinstance(p, dict) else p for p in person['path']]


def test_a_seed_always_gives_the_same_scene_and_seeds_differ():
    assert generate_scenario(2003) == generate_scenario(2003)
    scenes = [generate_scenario(seed) for seed in ALL_SEEDS]
    assert len({repr(scene['people']) for scene in scenes}) == len(ALL_SEEDS)


def test_tuning_and_evaluation_seeds_are_disjoint_and_ten_each():
    assert not set(TUNING_SEEDS) & set(EVALUATION_SEEDS)
    assert len(TUNING_SEEDS) >= 10 and len(EVALUATION_SEEDS) >= 10


def test_every_generated_scene_is_a_valid_scenario(tmp_path):
    for seed in ALL_SEEDS:
        scenario = parse_scenario(generate_scenario(seed), source=f'seed {seed}')
        assert 2 <= len(scenario.people) <= 5, seed
        assert scenario.frames >= 300, seed
        # The file written for the cache reads back as the same scene.
        assert load_scenario(str(generated_scenario_file(seed, tmp_path))) == \
            parse_scenario(generate_scenario(seed), source=str(tmp_path / f'generated_{seed}.yaml'))


def test_the_evaluation_scenes_have_people_crossing_the_image_border_and_furniture():
    people = [p for seed in EVALUATION_SEEDS for p in generate_scenario(seed)['people']]
    through_border = [p for p in people if any(outside_view(w) for w in waypoints(p))]
    assert len(through_border) >= len(people) / 4, f'{len(through_border)} of {len(people)} cross the border'
    assert sum(len(generate_scenario(seed)['obstacles']) for seed in EVALUATION_SEEDS) >= 10


def test_furniture_stands_clear_of_every_path():
    for seed in ALL_SEEDS:
        scene = generate_scenario(seed)
        for obstacle in scene['obstacles']:
            for person in scene['people']:
                points = waypoints(person)
                for a, b in zip(points, points[1:] or points):
                    (ax, ay), (bx, by), (px, py) = a, b, obstacle['at']
                    length2 = (bx - ax) ** 2 + (by - ay) ** 2
                    along = (px - ax) * (bx - ax) + (py - ay) * (by - ay)
                    t = 0.0 if not length2 else max(0.0, min(1.0, along / length2))
                    gap = math.hypot(px - ax - t * (bx - ax), py - ay - t * (by - ay))
                    assert gap >= 0.85, f'seed {seed}: {obstacle["type"]} {gap:.2f} m from person {person["id"]}'


def test_people_in_a_generated_tuning_scene_are_tracked(tmp_path):
    require_ros_graph()
    scenario = rendered_scenario(str(generated_scenario_file(TUNING_SEEDS[0], tmp_path)), frames=150)
    result = track_and_score(scenario, tmp_path)
    assert result.num_gt_tracks >= 2
    assert result.mota >= 0.8, result
    assert result.num_switches <= 1, result


def track_and_score(scenario, tmp_path):
    tracks_file = tmp_path / 'tracks.txt'
    subprocess.run(['rosrun', 'rgbd_people_tracking', 'track_bag', str(scenario.bag), '--out', str(tracks_file),
                    '--quiet'], check=True, stdout=subprocess.DEVNULL, timeout=300)
    return clear_mot.evaluate_sequence(mot_files.read_ground_truth(scenario.ground_truth),
                                       mot_files.read_tracks(tracks_file), name='generated',
                                       frames=[f.frame for f in mot_files.read_frames_file(scenario.frames)])


def test_close_range_seeds_are_their_own_and_give_valid_reproducible_scenes(tmp_path):
    assert not set(CLOSE_RANGE_TUNING_SEEDS) & set(CLOSE_RANGE_EVALUATION_SEEDS)
    assert not set(CLOSE_RANGE_SEEDS) & set(ALL_SEEDS)
    assert len(CLOSE_RANGE_TUNING_SEEDS) >= 5 and len(CLOSE_RANGE_EVALUATION_SEEDS) >= 5
    assert generate_scenario(CLOSE_RANGE_SEEDS[0]) == generate_scenario(CLOSE_RANGE_SEEDS[0])
    assert len({repr(generate_scenario(seed)['people']) for seed in CLOSE_RANGE_SEEDS}) == len(CLOSE_RANGE_SEEDS)
    for seed in CLOSE_RANGE_SEEDS:
        scenario = parse_scenario(generate_scenario(seed), source=f'seed {seed}')
        assert scenario.frames >= 450, seed
        assert load_scenario(str(generated_scenario_file(seed, tmp_path))) == \
            parse_scenario(generate_scenario(seed), source=str(tmp_path / f'generated_{seed}.yaml'))


def close_range_cases(scene):
    """The close-range situations of one generated scene, read from its geometry."""
    cases = set()
    people = scene['people']
    for person in people:
        points = waypoints(person)
        stops = [p for p in person['path'] if isinstance(p, dict)]
        for stop in stops:
            front = stop['at'][0] - CAMERA_AHEAD - BODY_HALF_DEPTH
            if 0.6 - 1e-6 <= front <= 1.2 and abs(stop['at'][1]) < 0.3:
                cases.add('walks up to 0.6-1.2 m')
            if 0.8 - BODY_HALF_DEPTH <= stop['at'][0] - CAMERA_AHEAD <= 2.0 and stop['wait'] >= 3.0:
                cases.add('stands 0.8-2 m in front for 3 s or more')
        if points[-1][0] < 0.0 and min(abs(p[1]) for p in points) < 0.9:
            cases.add('passes beside the camera')
        for other in people:
            stop, other_stop = points[1], waypoints(other)[1]
            if other is not person and other['start_time'] == person['start_time'] and \
                    abs(other_stop[0] - stop[0]) < 1e-6 and abs(other_stop[1] + stop[1]) < 1e-6:
                cases.add('two side by side')
    if 'path' in scene['robot']:
        cases.add('the robot following someone')
    return cases


def test_each_close_range_seed_set_has_every_situation_of_the_issue():
    expected = {'walks up to 0.6-1.2 m', 'stands 0.8-2 m in front for 3 s or more', 'passes beside the camera',
                'two side by side', 'the robot following someone'}
    for seeds in (CLOSE_RANGE_TUNING_SEEDS, CLOSE_RANGE_EVALUATION_SEEDS):
        found = set().union(*(close_range_cases(generate_scenario(seed)) for seed in seeds))
        assert found == expected, f'seeds {seeds[0]}-{seeds[-1]} lack {expected - found}'


def test_people_in_a_generated_close_range_tuning_scene_are_tracked(tmp_path):
    require_ros_graph()
    seed = CLOSE_RANGE_TUNING_SEEDS[0]
    scenario = rendered_scenario(str(generated_scenario_file(seed, tmp_path)))
    ground_truth = mot_files.read_ground_truth(scenario.ground_truth)
    assert sum(row.bb_top < 1.0 for row in ground_truth) >= 100, 'people with the head out of view'
    result = track_and_score(scenario, tmp_path)
    assert result.num_gt_tracks >= 3
    assert result.mota >= 0.9, result
    assert result.num_switches <= 1, result


def test_the_benchmark_deletes_the_generated_scenes_it_rendered_and_keeps_those_cached_before(tmp_path, monkeypatch):
    # A generated scene's bag is about 1 GB (300 frames) and renders again from its seed in seconds:
    # benchmark_accuracy drops the renders it made once scored, unless --keep-generated, and never a
    # cache entry that was there before it ran.
    require_ros_graph()
    from rgbd_people_tracking_tooling.accuracy_benchmark import generated_scenes_report
    monkeypatch.setenv('RGBD_PT_SCENARIO_CACHE', str(tmp_path / 'cache'))
    monkeypatch.setattr('rgbd_people_tracking_tooling.harness.scenario_generator.TUNING_SEEDS', TUNING_SEEDS[:2])
    monkeypatch.setattr('rgbd_people_tracking_tooling.harness.scenario_generator.CLOSE_RANGE_TUNING_SEEDS', ())

    def cached(seed):  # rendered_scenario finds it and renders nothing
        return not rendered_scenario(str(generated_scenario_file(seed)), frames=10).rendered

    kept_before = rendered_scenario(str(generated_scenario_file(TUNING_SEEDS[1])), frames=10)
    assert kept_before.rendered
    (tmp_path / 'out').mkdir()
    lines = generated_scenes_report('tuning', 10, tmp_path / 'out', keep_generated=False)
    assert any(line.startswith(f'| {TUNING_SEEDS[0]} | tuning |') for line in lines), lines
    assert not (tmp_path / 'cache' / f'generated_{TUNING_SEEDS[0]}_f10').exists()
    assert kept_before.bag.is_file() and cached(TUNING_SEEDS[1])
    generated_scenes_report('tuning', 10, tmp_path / 'out', keep_generated=True)
    assert cached(TUNING_SEEDS[0])
