"""Follower parameters and input conversion: documented defaults, clear errors on bad input (no ROS)."""
import dataclasses
import math
import pathlib
from types import SimpleNamespace

import pytest
import yaml

from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.tracks import TrackState, people_from_track_array

CONFIG = pathlib.Path(__file__).resolve().parents[2] / "config" / "follower.yaml"


def test_config_file_documents_every_parameter_with_its_default():
    documented = yaml.safe_load(CONFIG.read_text())
    defaults = dataclasses.asdict(FollowerParams())
    assert sorted(documented) == sorted(defaults), "config/follower.yaml and FollowerParams list different keys"
    for key, value in defaults.items():
        assert documented[key] == value, f"config/follower.yaml: {key} is {documented[key]!r}, the code says {value!r}"


def test_config_file_loads_as_parameters():
    params, unknown = FollowerParams.from_mapping(yaml.safe_load(CONFIG.read_text()), source=str(CONFIG))
    assert params == FollowerParams() and unknown == []


def test_values_from_a_mapping_override_defaults_and_integers_pass_as_floats():
    params, unknown = FollowerParams.from_mapping({"follow_distance": 2, "initial_target_id": 4, "typo_rate": 3})
    assert params.follow_distance == 2.0 and isinstance(params.follow_distance, float)
    assert params.initial_target_id == 4
    assert unknown == ["typo_rate"]


@pytest.mark.parametrize("mapping, message", [
    ({"follow_distance": "far"}, "'follow_distance' must be float"),
    ({"allow_reverse": 1}, "'allow_reverse' must be bool"),
    ({"initial_target_id": 2.5}, "'initial_target_id' must be int"),
    ({"max_linear_speed": -0.1}, "'max_linear_speed' must be a positive number"),
    ({"stale_timeout": float("nan")}, "'stale_timeout' must be a positive number"),
    ({"min_distance": 1.2}, "'min_distance' \\(1.2\\) must be smaller than 'follow_distance'"),
    ({"vanish_timeout": 3.0}, "'vanish_timeout'"),
])
def test_bad_values_are_reported_with_the_source_and_key(mapping, message):
    with pytest.raises(ValueError, match=message) as error:
        FollowerParams.from_mapping(mapping, source="/person_follower private parameters")
    assert str(error.value).startswith("/person_follower private parameters")


def fake_track(track_id, x, y, state=1, vx=0.0, time_since_detection=0.0):
    return SimpleNamespace(id=track_id, state=state, position=SimpleNamespace(x=x, y=y, z=0.0),
                           velocity=SimpleNamespace(x=vx, y=0.0, z=0.0), time_since_detection=time_since_detection)


def test_track_array_conversion_keeps_good_tracks_and_names_bad_ones():
    message = SimpleNamespace(header=SimpleNamespace(frame_id="odom"), tracks=[
        fake_track(1, 1.0, 2.0, state=2, vx=0.5, time_since_detection=0.3),
        fake_track(2, math.nan, 0.0),
        fake_track(3, 1.0, 0.0, state=7),
    ])
    people, problems = people_from_track_array(message)
    assert [p.track_id for p in people] == [1]
    assert people[0].state == TrackState.OCCLUDED and people[0].vx == 0.5
    assert people[0].time_since_detection == pytest.approx(0.3)
    assert len(problems) == 2
    assert "track 2: field x is not finite" in problems[0] and "'odom'" in problems[0]
    assert "track 3: unknown state 7" in problems[1]
