"""The closed-loop test's recording: samples for the pass criteria, when the target left, and whether
the followed track stayed on the target person (a swap keeps the id but changes the person)."""
import pytest

from rgbd_people_tracking_tooling.simulation.closed_loop_record import ClosedLoopRecording, PositionsAt, StatusSample
from rgbd_people_tracking_tooling.simulation.follow_metrics import evaluate_following

RATE = 10.0


def _recording(track_follows_other_from=None, target_leaves_at=None, frames=40):
    """Target (person 1) walks along y = 0, person 2 along y = 1; the robot drives 1 m behind the
    target; track 7 is the target's track, optionally taken over by person 2 at some time."""
    recording = ClosedLoopRecording(target_person=1)
    origin = 100.0
    for k in range(frames):
        t = origin + k / RATE
        people = {2: (1.0 + 0.5 * k / RATE, 1.0)}
        if target_leaves_at is None or k / RATE < target_leaves_at:
            people[1] = (1.0 + 0.5 * k / RATE, 0.0)
        recording.truth.append(PositionsAt(t, people))
        swapped = track_follows_other_from is not None and k / RATE >= track_follows_other_from
        tracked = people[2] if swapped else people.get(1, people[2])
        recording.tracks.append(PositionsAt(t, {7: (tracked[0] + 0.05, tracked[1]), 8: people[2]}))
        stopped = target_leaves_at is not None and k / RATE >= target_leaves_at + 0.2
        recording.status.append(StatusSample(t + 0.01, 0.5 * k / RATE, 0.0, 0.0, 0.0 if stopped else 0.5, 0.0,
                                             7, 'target_vanished' if stopped else 'following'))
    return recording


def test_a_faithful_track_is_on_the_target_in_every_frame():
    identity = _recording().check_identity(max_error=0.5)
    assert identity.followed_ids == (7,)
    assert identity.frames == 40 and identity.frames_on_target == 40
    assert identity.taken_by == ()
    assert identity.worst_error == pytest.approx(0.05)


def test_a_track_taken_over_by_another_person_is_a_swap_even_with_the_same_id():
    identity = _recording(track_follows_other_from=2.0).check_identity(max_error=0.5)
    assert identity.followed_ids == (7,)
    assert identity.taken_by == (2,)
    assert identity.frames_on_target == 20
    assert identity.worst_error == pytest.approx(1.0, abs=0.01)


def test_samples_leave_time_and_stop_delay_follow_the_truth_frames():
    recording = _recording(target_leaves_at=3.0)
    assert recording.leave_time() == pytest.approx(3.0)
    samples = recording.follow_samples()
    assert samples[0].time == pytest.approx(0.01)
    assert samples[29].target_xy is not None and samples[30].target_xy is None
    report = evaluate_following(samples, band=(0.7, 1.5), leave_time=recording.leave_time())
    assert report.fraction_in_band_and_view == 1.0
    assert report.stop_delay == pytest.approx(0.21)


def test_a_target_that_never_leaves_has_no_leave_time():
    assert _recording().leave_time() is None


def test_json_round_trip_keeps_everything():
    recording = _recording(target_leaves_at=1.0, frames=15)
    recording.meta = {'scenario': 'x', 'frames': 15}
    again = ClosedLoopRecording.from_json(recording.to_json())
    assert again == recording
    assert sorted(again.people_paths()) == [1, 2]


def test_an_empty_recording_says_what_is_missing():
    with pytest.raises(ValueError, match='no ground-truth frame'):
        ClosedLoopRecording(target_person=1).follow_samples()
