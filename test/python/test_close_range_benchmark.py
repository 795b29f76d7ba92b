"""benchmark_accuracy's close-range figure: the share of ground-truth boxes with the head out of
view (clipped at the image's top row) that no track box matches."""
from rgbd_people_tracking_tooling.accuracy_benchmark import head_out_of_view_misses
from rgbd_people_tracking_tooling.harness import clear_mot
from rgbd_people_tracking_tooling.harness.mot_files import MotRow


def _row(frame, person, top, visibility=1.0, left=100.0):
    return MotRow(frame, person, left, top, 120.0, 300.0, visibility, 1.0, 0.0, 0.0)


def test_counts_only_unmatched_boxes_cut_by_the_top_border():
    ground_truth = [_row(1, 1, 0.0), _row(1, 2, 40.0, left=400.0), _row(2, 1, 0.0), _row(2, 2, 0.0, left=400.0)]
    # Person 1 is tracked in both frames, person 2 in neither.
    tracks = [_row(1, 7, 0.0), _row(2, 7, 0.0)]
    result = clear_mot.evaluate_sequence(ground_truth, tracks, frames=[1, 2])
    assert head_out_of_view_misses(ground_truth, result, [1, 2]) == (3, 1)


def test_dont_care_boxes_and_other_frames_are_left_out():
    ground_truth = [_row(1, 1, 0.0, visibility=0.1), _row(2, 1, 0.0), _row(3, 1, 0.0)]
    result = clear_mot.evaluate_sequence(ground_truth, [], frames=[1, 2])
    assert head_out_of_view_misses(ground_truth, result, [1, 2]) == (1, 1)
