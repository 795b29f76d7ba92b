"""CLEAR MOT / IDF1 of harness.clear_mot against py-motmetrics 1.4.0 and hand-computed values."""
import math

import numpy as np
import pytest

from rgbd_people_tracking_tooling.harness.clear_mot import (
    box_iou, evaluate_sequence, max_matching_min_cost, sum_results)
from rgbd_people_tracking_tooling.harness.mot_files import MotRow

mm = pytest.importorskip('motmetrics')

MOTMETRICS_NAMES = ['mota', 'motp', 'num_false_positives', 'num_misses', 'num_switches', 'idf1',
                    'idtp', 'idfp', 'idfn', 'num_objects', 'num_predictions', 'num_frames',
                    'num_unique_objects', 'num_matches', 'mostly_tracked', 'partially_tracked',
                    'mostly_lost', 'num_fragmentations']


def row(frame, track_id, left, top, width=40.0, height=100.0, visibility=1.0, x=0.0, y=0.0, z=0.0):
    return MotRow(frame, track_id, float(left), float(top), float(width), float(height),
                  float(visibility), float(x), float(y), float(z))


def motmetrics_accumulator(ground_truth, tracks):
    """The reference: py-motmetrics fed with 1 - IoU distances, NaN above 0.5 (IoU below 0.5)."""
    acc = mm.MOTAccumulator(auto_id=False)
    frames = sorted({r.frame for r in ground_truth} | {r.frame for r in tracks})
    for frame in frames:
        gts = sorted((r for r in ground_truth if r.frame == frame), key=lambda r: r.id)
        trks = sorted((r for r in tracks if r.frame == frame), key=lambda r: r.id)
        dists = mm.distances.iou_matrix([r.box for r in gts], [r.box for r in trks], max_iou=0.5)
        acc.update([r.id for r in gts], [r.id for r in trks], dists, frameid=frame)
    return acc


def motmetrics_summary(ground_truth, tracks):
    acc = motmetrics_accumulator(ground_truth, tracks)
    summary = mm.metrics.create().compute(acc, metrics=MOTMETRICS_NAMES, name='seq')
    return {name: float(summary[name].iloc[0]) for name in MOTMETRICS_NAMES}, acc


def assert_same_as_motmetrics(ground_truth, tracks):
    """Every metric both compute is equal; the matched pairs are the same pairs."""
    expected, acc = motmetrics_summary(ground_truth, tracks)
    result = evaluate_sequence(ground_truth, tracks, min_visibility=0.0)
    assert result.num_frames == expected['num_frames']
    assert result.num_gt == expected['num_objects']
    assert result.num_predictions == expected['num_predictions']
    assert result.num_gt_tracks == expected['num_unique_objects']
    assert result.num_false_positives == expected['num_false_positives']
    assert result.num_misses == expected['num_misses']
    assert result.num_switches == expected['num_switches']
    assert result.num_matches == expected['num_matches'] + expected['num_switches']
    assert result.idtp == expected['idtp']
    assert result.idfp == expected['idfp']
    assert result.idfn == expected['idfn']
    assert result.mostly_tracked == expected['mostly_tracked']
    assert result.partially_tracked == expected['partially_tracked']
    assert result.mostly_lost == expected['mostly_lost']
    assert result.num_fragmentations == expected['num_fragmentations']
    assert result.mota == pytest.approx(expected['mota'], abs=1e-12)
    assert result.idf1 == pytest.approx(expected['idf1'], abs=1e-12)
    if result.num_matches:
        assert result.motp == pytest.approx(1.0 - expected['motp'], abs=1e-12)
    events = acc.mot_events
    matched = events[events.Type.isin(['MATCH', 'SWITCH'])]
    expected_pairs = {(int(f), int(o), int(h)) for (f, _), o, h in zip(matched.index, matched.OId, matched.HId)}
    assert {(m.frame, m.gt_id, m.track_id) for m in result.matches} == expected_pairs
    switched = events[events.Type == 'SWITCH']
    assert {(m.frame, m.gt_id) for m in result.matches if m.is_switch} == {
        (int(f), int(o)) for (f, _), o in zip(switched.index, switched.OId)}
    return result


def two_walkers(num_frames=10):
    """Two people walking apart, 40 x 100 px boxes, floor points 1 m apart."""
    gt = []
    for frame in range(1, num_frames + 1):
        gt.append(row(frame, 1, 100 + 5 * frame, 200, x=1.0, y=0.1 * frame))
        gt.append(row(frame, 2, 400 - 5 * frame, 210, x=2.0, y=-0.1 * frame))
    return gt


def relabel(rows, old_id, new_id, frames=None):
    """The rows with id old_id renamed new_id (in the given frames only, if any)."""
    return [MotRow(r.frame, new_id, *r.box, r.visibility, *r.position)
            if r.id == old_id and (frames is None or r.frame in frames) else r for r in rows]


def test_box_iou_of_known_boxes():
    iou = box_iou([[0, 0, 10, 10]], [[0, 0, 10, 10], [5, 0, 10, 10], [20, 20, 5, 5], [0, 0, 10, 5]])
    assert iou[0].tolist() == pytest.approx([1.0, 50 / 150, 0.0, 0.5])


def test_matching_prefers_more_matches_over_lower_cost():
    # Pairing row 0 with column 0 alone is cheapest but leaves row 1 unmatched.
    costs = np.array([[0.1, 0.2], [0.3, np.nan]])
    rows, cols = max_matching_min_cost(costs)
    assert sorted(zip(rows.tolist(), cols.tolist())) == [(0, 1), (1, 0)]


def test_perfect_tracking():
    gt = two_walkers()
    result = assert_same_as_motmetrics(gt, relabel(relabel(gt, 1, 7), 2, 9))
    assert (result.mota, result.motp, result.idf1) == (1.0, 1.0, 1.0)
    assert result.num_switches == result.num_false_positives == result.num_misses == 0
    assert result.mean_position_error == 0.0
    assert (result.num_gt, result.num_gt_tracks, result.num_frames) == (20, 2, 10)
    assert result.mostly_tracked == 2 and result.mostly_lost == 0


def test_a_missed_person_counts_one_false_negative():
    gt = two_walkers()
    tracks = [r for r in gt if not (r.frame == 4 and r.id == 1)]
    result = assert_same_as_motmetrics(gt, tracks)
    assert result.num_misses == 1 and result.miss_rate == pytest.approx(1 / 20)
    assert result.mota == pytest.approx(1 - 1 / 20)
    assert result.idf1 == pytest.approx(2 * 19 / 39)


def test_a_false_positive():
    gt = two_walkers()
    tracks = gt + [row(5, 3, 600, 50)]
    result = assert_same_as_motmetrics(gt, tracks)
    assert result.num_false_positives == 1 and result.false_positive_rate == pytest.approx(1 / 20)
    assert result.mota == pytest.approx(1 - 1 / 20)


def test_an_id_switch():
    gt = two_walkers()
    tracks = relabel(gt, 1, 3, frames=set(range(6, 11)))
    result = assert_same_as_motmetrics(gt, tracks)
    assert result.num_switches == 1
    assert result.mota == pytest.approx(1 - 1 / 20)
    assert result.idtp == 15 and result.idf1 == pytest.approx(30 / 40)


def test_swapped_identities_at_a_crossing_are_two_switches():
    gt = two_walkers()
    swapped = [MotRow(r.frame, (3 - r.id) if r.frame > 5 else r.id, *r.box, r.visibility, *r.position)
               for r in gt]
    result = assert_same_as_motmetrics(gt, swapped)
    assert result.num_switches == 2


def test_a_fragmented_track_is_misses_and_a_fragmentation_not_a_switch():
    gt = two_walkers()
    tracks = [r for r in gt if not (r.id == 1 and r.frame in (4, 5))]
    result = assert_same_as_motmetrics(gt, tracks)
    assert (result.num_misses, result.num_switches, result.num_fragmentations) == (2, 0, 1)


def test_a_track_resumed_under_a_new_id_is_a_switch():
    gt = two_walkers()
    tracks = relabel([r for r in gt if not (r.id == 1 and r.frame in (4, 5))], 1, 5, frames=set(range(6, 11)))
    result = assert_same_as_motmetrics(gt, tracks)
    assert (result.num_misses, result.num_switches) == (2, 1)


@pytest.mark.parametrize('width, expect_match', [(49.0, False), (50.0, True), (51.0, True)])
def test_iou_threshold_at_one_half(width, expect_match):
    # A 100 px wide box against a box of the given width with the same left edge: IoU = width / 100.
    gt = [row(1, 1, 0, 0, width=100, height=50)]
    tracks = [row(1, 1, 0, 0, width=width, height=50)]
    result = assert_same_as_motmetrics(gt, tracks)
    assert result.num_matches == int(expect_match)
    assert result.num_misses == result.num_false_positives == int(not expect_match)
    if expect_match:
        assert result.motp == pytest.approx(width / 100)


def test_an_earlier_correspondence_is_kept_while_still_valid():
    # Frame 2: track 2 fits person 1 better, but track 1 still overlaps it by IoU >= 0.5.
    gt = [row(1, 1, 0, 0, width=100), row(2, 1, 0, 0, width=100)]
    tracks = [row(1, 1, 0, 0, width=100), row(2, 1, 0, 0, width=60), row(2, 2, 0, 0, width=95)]
    result = assert_same_as_motmetrics(gt, tracks)
    assert [(m.frame, m.track_id) for m in result.matches] == [(1, 1), (2, 1)]
    assert (result.num_switches, result.num_false_positives) == (0, 1)
    assert result.motp == pytest.approx((1.0 + 0.6) / 2)


def test_mean_3d_error_of_matches():
    gt = two_walkers()
    tracks = [MotRow(r.frame, r.id, *r.box, r.visibility, r.x + 0.3, r.y - 0.4, r.z) for r in gt]
    result = evaluate_sequence(gt, tracks)
    assert result.mean_position_error == pytest.approx(0.5)


def test_tracks_in_frames_without_ground_truth_are_false_positives():
    gt = two_walkers(3)
    tracks = gt + [row(4, 1, 100, 100)]
    result = assert_same_as_motmetrics(gt, tracks)
    assert result.num_frames == 4 and result.num_false_positives == 1
    assert evaluate_sequence(gt, gt, frames=range(1, 8)).num_frames == 7


def test_dont_care_person_is_neither_a_miss_nor_makes_a_false_positive():
    gt = [row(1, 1, 0, 0, visibility=0.9), row(1, 2, 300, 0, visibility=0.1)]
    tracked_both = [row(1, 1, 0, 0), row(1, 2, 300, 0)]
    result = evaluate_sequence(gt, tracked_both, min_visibility=0.25)
    assert (result.num_gt, result.num_matches, result.num_false_positives, result.num_misses) == (1, 1, 0, 0)
    assert (result.num_ignored_gt, result.num_ignored_tracks, result.num_predictions) == (1, 1, 1)
    assert result.mota == 1.0 and result.idf1 == 1.0
    missed_the_hidden_one = evaluate_sequence(gt, tracked_both[:1], min_visibility=0.25)
    assert missed_the_hidden_one.num_misses == 0 and missed_the_hidden_one.mota == 1.0
    # The same rows all count when min_visibility is 0.
    assert evaluate_sequence(gt, tracked_both[:1], min_visibility=0.0).num_misses == 1


def test_a_visible_person_takes_the_track_before_a_dont_care_one():
    # One track overlapping a visible person (IoU 70/120) and a hidden one better (IoU 0.9).
    gt = [row(1, 1, 0, 0, width=100, visibility=1.0), row(1, 2, 30, 0, width=100, visibility=0.0)]
    tracks = [row(1, 5, 30, 0, width=90)]
    assert box_iou([r.box for r in gt], [tracks[0].box])[:, 0] == pytest.approx([70 / 120, 0.9])
    result = evaluate_sequence(gt, tracks)
    assert (result.num_matches, result.num_misses, result.num_ignored_tracks) == (1, 0, 0)


def test_dont_care_rows_equal_motmetrics_without_them():
    """Dropping don't-care rows and the tracks on them, motmetrics gives the same numbers."""
    gt, tracks = random_sequence(np.random.default_rng(7), num_frames=40, num_people=5)
    result = evaluate_sequence(gt, tracks, min_visibility=0.5)
    assert result.num_ignored_gt > 0 and result.num_ignored_tracks > 0
    kept_gt = [r for r in gt if r.visibility >= 0.5]
    ignored = set()
    for frame in {r.frame for r in tracks}:
        hidden = sorted((r for r in gt if r.frame == frame and r.visibility < 0.5), key=lambda r: r.id)
        trks = sorted((r for r in tracks if r.frame == frame), key=lambda r: r.id)
        matched = {m.track_id for m in result.matches if m.frame == frame}
        free = [t for t in trks if t.id not in matched]
        if hidden and free:
            iou = box_iou([r.box for r in hidden], [t.box for t in free])
            _, cols = max_matching_min_cost(np.where(iou >= 0.5, 1 - iou, np.nan))
            ignored |= {(frame, free[c].id) for c in cols}
    assert len(ignored) == result.num_ignored_tracks
    kept_tracks = [t for t in tracks if (t.frame, t.id) not in ignored]
    expected = assert_same_as_motmetrics(kept_gt, kept_tracks)
    for name in ('mota', 'motp', 'idf1', 'num_switches', 'num_false_positives', 'num_misses',
                 'mostly_tracked', 'num_fragmentations'):
        assert getattr(result, name) == pytest.approx(getattr(expected, name)), name


def random_sequence(rng, num_frames, num_people, noise=1.0):
    """Seeded ground truth (people walking and crossing) and a noisy tracker: jittered boxes, misses,
    false positives, duplicate boxes, identity swaps between people and re-labelled fragments.
    noise scales the box jitter and how often each kind of error happens."""
    gt, tracks = [], []
    next_track_id = 100
    track_of = {}
    for person in range(1, num_people + 1):
        start = int(rng.integers(1, num_frames // 2))
        end = int(rng.integers(start + 3, num_frames + 1))
        left, top = rng.uniform(0, 500), rng.uniform(100, 250)
        speed = rng.uniform(-8, 8)
        width, height = rng.uniform(30, 80), rng.uniform(90, 220)
        x, y = rng.uniform(1, 6), rng.uniform(-2, 2)
        track_of[person] = person
        for frame in range(start, end + 1):
            box_left = left + speed * (frame - start) + rng.normal(0, 1)
            gt.append(MotRow(frame, person, box_left, top, width, height, float(rng.uniform(0, 1)),
                             x + 0.02 * speed * (frame - start), y, 0.0))
    for frame in range(1, num_frames + 1):
        people = [r for r in gt if r.frame == frame]
        if len(people) >= 2 and rng.random() < 0.08 * noise:  # swap two identities from here on
            a, b = rng.choice([p.id for p in people], size=2, replace=False)
            track_of[a], track_of[b] = track_of[b], track_of[a]
        used = set()
        for person in people:
            if rng.random() < 0.03 * noise:  # the track restarts under a new id
                track_of[person.id] = next_track_id
                next_track_id += 1
            if rng.random() < 0.12 * noise:
                continue
            scale = 1 + noise * rng.uniform(-0.3, 0.3)
            box = (person.bb_left + rng.normal(0, 0.15 * noise * person.bb_width),
                   person.bb_top + rng.normal(0, 8 * noise),
                   person.bb_width * scale, person.bb_height * (1 + noise * rng.uniform(-0.2, 0.2)))
            track_id = track_of[person.id]
            if track_id in used:
                continue
            used.add(track_id)
            tracks.append(MotRow(frame, track_id, *box, float(rng.uniform(-1, 2)),
                                 person.x + rng.normal(0, 0.1), person.y + rng.normal(0, 0.1), 0.0))
            if rng.random() < 0.05 * noise:  # a second, duplicate box on the same person
                tracks.append(MotRow(frame, next_track_id, box[0] + rng.normal(0, 4), box[1], box[2], box[3],
                                     0.0, person.x, person.y, 0.0))
                next_track_id += 1
        for _ in range(rng.poisson(0.3 * noise)):
            tracks.append(MotRow(frame, next_track_id, rng.uniform(0, 600), rng.uniform(0, 300),
                                 rng.uniform(30, 80), rng.uniform(90, 220), 0.0, rng.uniform(1, 6), 0.0, 0.0))
            next_track_id += 1
    return gt, tracks


@pytest.mark.parametrize('noise', [0.3, 1.0])
@pytest.mark.parametrize('seed', range(8))
def test_random_sequences_equal_motmetrics(seed, noise):
    rng = np.random.default_rng(seed)
    gt, tracks = random_sequence(rng, num_frames=int(rng.integers(30, 80)), num_people=int(rng.integers(2, 8)),
                                 noise=noise)
    result = assert_same_as_motmetrics(gt, tracks)
    expected_error = np.mean([math.dist(g.position, t.position) for m in result.matches
                              for g in gt if g.frame == m.frame and g.id == m.gt_id
                              for t in tracks if t.frame == m.frame and t.id == m.track_id])
    assert result.mean_position_error == pytest.approx(expected_error)


def test_random_sequences_hold_every_kind_of_error():
    results = [evaluate_sequence(*random_sequence(np.random.default_rng(seed), 50, 5), min_visibility=0.0)
               for seed in range(12)]
    total = sum_results(results)
    assert min(total.num_switches, total.num_misses, total.num_false_positives, total.num_fragmentations) > 5
    assert 0.3 < total.mota < 0.95 and 0.55 < total.motp < 0.95 and 0.3 < total.idf1 < 0.95


def test_summed_sequences_equal_motmetrics_overall():
    sequences = [random_sequence(np.random.default_rng(seed), num_frames=40, num_people=4) for seed in (20, 21, 22)]
    results = [evaluate_sequence(gt, tracks, name=f's{i}', min_visibility=0.0)
               for i, (gt, tracks) in enumerate(sequences)]
    total = sum_results(results)
    accs = [motmetrics_accumulator(gt, tracks) for gt, tracks in sequences]
    summary = mm.metrics.create().compute_many(accs, metrics=MOTMETRICS_NAMES, names=['s0', 's1', 's2'],
                                               generate_overall=True)
    overall = summary.loc['OVERALL']
    assert total.num_frames == sum(r.num_frames for r in results)
    assert total.num_gt == overall['num_objects']
    assert total.num_switches == overall['num_switches']
    assert total.mota == pytest.approx(overall['mota'])
    assert total.motp == pytest.approx(1 - overall['motp'])
    assert total.idf1 == pytest.approx(overall['idf1'])
    assert total.name == 'total' and total.frames == []


def test_empty_sequences_give_nan_not_errors():
    result = evaluate_sequence([], [])
    assert result.num_frames == 0 and math.isnan(result.mota) and math.isnan(result.motp)
    only_tracks = evaluate_sequence([], [row(1, 1, 0, 0)])
    assert only_tracks.num_false_positives == 1 and only_tracks.idf1 == 0.0
    assert only_tracks.to_dict()['mota'] is None


def test_bad_threshold_is_rejected():
    with pytest.raises(ValueError, match='iou_threshold'):
        evaluate_sequence([], [], iou_threshold=0.0)


def test_an_id_twice_in_one_frame_is_refused():
    with pytest.raises(ValueError, match='tracks of frame 1 hold an id twice'):
        evaluate_sequence([row(1, 1, 0, 0)], [row(1, 4, 0, 0), row(1, 4, 50, 0)])
