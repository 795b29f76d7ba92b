"""Scenario files: validation errors that name the file and field, and the built-in scenarios."""
import math

import pytest

from rgbd_people_tracking_tooling.harness.scenario import (ScenarioError, builtin_scenarios, load_scenario,
                                                           parse_scenario)
from rgbd_people_tracking_tooling.harness.scenario_checks import scenario_facts

MINIMAL = {'people': [{'id': 1, 'path': [[3.0, 0.0]]}]}


def _error(data, source='test.yaml'):
    with pytest.raises(ScenarioError) as info:
        parse_scenario(data, source=source)
    return str(info.value)


def test_minimal_scenario_gets_documented_defaults():
    scenario = parse_scenario(MINIMAL, source='minimal.yaml', default_name='minimal')
    assert scenario.name == 'minimal'
    assert scenario.frames == 750 and scenario.rate == 30.0 and scenario.depth_resolution == 'vga'
    assert [s.name for s in scenario.sensors] == ['camera']
    assert scenario.sensors[0].tilt == pytest.approx(math.radians(5.0))
    assert scenario.people[0].height == 1.75


@pytest.mark.parametrize('data, field, words', [
    ({'people': [{'id': 1, 'path': [[3, 'a']]}]}, 'people[0].path[0]', 'expected [x, y]'),
    ({'people': [{'id': 1, 'hieght': 1.8, 'path': [[3, 0]]}]}, 'people[0].hieght', "unknown field 'hieght'"),
    ({'people': [{'id': 1, 'path': [[3, 0]], 'height': 3.5}]}, 'people[0].height', 'must be <= 2.2'),
    ({'people': [{'id': 1, 'path': [[3, 0]], 'shirt': 'chartreuse'}]}, 'people[0].shirt', 'unknown colour'),
    ({'people': [{'id': 1, 'path': [[3, 0]], 'shirt': [300, 0, 0]}]}, 'people[0].shirt', '0..255'),
    ({'people': [{'id': 1, 'path': [{'at': [3, 0], 'speed': -1}]}]}, 'people[0].path[0].speed', '>= 0.05'),
    ({'people': [{'id': 1, 'path': [[3, 0]]}, {'id': 1, 'path': [[4, 0]]}]}, 'people[1].id', 'used twice'),
    ({'people': [{'path': [[3, 0]]}]}, 'people[0].id', 'missing required field'),
    ({'people': [{'id': 1}]}, 'people[0].path', 'missing required field'),
    ({'frames': 'many', 'people': []}, 'frames', 'expected an integer'),
    ({'depth_resolution': 'hd', 'people': []}, 'depth_resolution', 'vga, qvga, qqvga'),
    ({'room': {'x': [5, 1]}, 'people': []}, 'room.x', 'min < max'),
    ({'sensors': [{'name': 'cam-1'}], 'people': []}, 'sensors[0].name', 'not a valid ROS name'),
    ({'sensors': [{'name': 'cam', 'orientation': 'sideways'}], 'people': []}, 'sensors[0].orientation',
     'landscape, portrait'),
    ({'obstacles': [{'type': 'sofa', 'at': [1, 1]}], 'people': []}, 'obstacles[0].type', 'expected one of'),
    ({'obstacles': [{'type': 'box', 'at': [1, 1]}], 'people': []}, 'obstacles[0].size', 'missing'),
    ({'robot': {'pose': [0, 0]}, 'people': []}, 'robot.pose', 'expected [x, y, z]'),
    ({}, 'people', 'missing required field'),
    ({'people': [{'id': 1, 'path': [[3, 0], [30, 0]]}]}, 'people[0].path[1]', 'outside the room'),
    ({'robot': {'pose': [19.8, 0, 0]}, 'people': []}, 'robot.pose', 'outside the room'),
    ({'robot': {'path': [[0, 0], [25, 0]]}, 'people': []}, 'robot.path[1]', 'outside the room'),
    ({'sensors': [{'mount': [0, 0, 3.5]}], 'people': []}, 'sensors[0].mount', 'between 0.1 m'),
    (['not', 'a', 'mapping'], '<top level>', 'expected a mapping'),
])
def test_invalid_fields_are_named_with_the_file(data, field, words):
    message = _error(data)
    assert message.startswith(f'test.yaml: {field}: '), message
    assert words in message


def test_invalid_yaml_names_file_and_line(tmp_path):
    path = tmp_path / 'broken.yaml'
    path.write_text('people:\n  - id: 1\n    path: [[1, 2]\n')
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path))
    assert str(path) in str(info.value) and 'line' in str(info.value) and 'invalid yaml' in str(info.value)


def test_unknown_scenario_lists_the_built_in_ones():
    with pytest.raises(ScenarioError) as info:
        load_scenario('no_such_scenario')
    assert 'simple' in str(info.value) and 'ci_short' in str(info.value)


def test_built_in_scenarios_are_the_papers_test_set_plus_three_sensors_and_ci():
    assert {'simple', 'complex', 'obstacles', 'three_sensors', 'ci_short'} <= set(builtin_scenarios())
    sequences = [load_scenario(name) for name in ('simple', 'complex', 'obstacles')]
    for scenario in sequences:
        assert 700 <= scenario.frames <= 800
        assert scenario.robot.path is not None and len(scenario.robot.path) == 2   # one direction
    assert not sequences[0].obstacles and not sequences[1].obstacles and sequences[2].obstacles
    assert 'coat_rack' in {o.type for o in sequences[2].obstacles}
    assert 12 <= sum(len(s.people) for s in sequences) <= 18      # the paper: 13 tracks
    assert any(p.shirt == s.room.carpet for s in sequences for p in s.people)   # sweater like the carpet
    three = load_scenario('three_sensors')
    assert [s.name for s in three.sensors] == ['cam1', 'cam2', 'cam3']
    assert all(s.orientation == 'portrait' for s in three.sensors) and three.robot.path is None
    assert load_scenario('ci_short').frames <= 90


@pytest.mark.parametrize('name', ['simple', 'complex', 'obstacles', 'three_sensors', 'ci_short'])
def test_built_in_scenarios_have_no_collisions_and_stay_in_the_room(name):
    facts = scenario_facts(load_scenario(name), step=0.1)
    assert facts.collisions == []
    assert facts.outside_room == []


def test_interactions_the_paper_lists_are_present():
    complex_facts = scenario_facts(load_scenario('complex'), step=0.05)
    assert 0.1 <= complex_facts.min_person_gap <= 0.25           # side by side down to 0.2 m
    assert complex_facts.standing_people
    obstacle_facts = scenario_facts(load_scenario('obstacles'), step=0.05)
    assert 0.0 <= obstacle_facts.min_obstacle_gap <= 0.06        # passing 0.05 m from objects
    assert obstacle_facts.standing_people
