"""CLEAR MOT (Bernardin and Stiefelhagen 2008) and identity (Ristani et al. 2016) metrics.

Definitions, as the paper's Table 3 uses them (see docs/architecture.md):
- A ground-truth box and a track box can match when their IoU >= `iou_threshold` (0.5).
- Matching, frame by frame: first every ground-truth person keeps the track it was last matched to,
  if that track is in the frame and still overlaps enough; the rest are paired by a Hungarian
  assignment that maximises the number of matches and then minimises the sum of (1 - IoU).
  A match to a different track than the person's last one is an ID switch.
- MOTP = mean IoU of the matches; MOTA = 1 - sum(FN + FP + IDSW) / sum(GT); FP and FN rates are
  fractions of the ground-truth count; the 3D error is the mean distance between the x,y,z floor
  points of matched pairs.
- IDF1 = 2 IDTP / (GT + predictions), IDTP from the global one-to-one assignment of ground-truth
  identities to track identities that maximises the number of frames in which they match.
- Mostly tracked / lost: ground-truth identities matched in >= 80 % / < 20 % of their frames.

"Don't care" ground truth: a row whose visibility is below `min_visibility` (default 0.25: below
30 % visible the HOG detector is near chance, synthetic-data.md) is neither expected nor penalised.
Matching is done against the other ground truth first; tracks left unmatched that overlap a
don't-care person (IoU >= threshold, one-to-one) are then dropped: neither TP nor FP, and not counted
as predictions for IDF1. An unmatched don't-care person is not a miss. With `min_visibility=0` every
row counts and the numbers equal py-motmetrics' (test/python/test_clear_mot.py checks this).
"""
import math
from dataclasses import dataclass, field, fields

import numpy as np
from scipy.optimize import linear_sum_assignment

DEFAULT_IOU_THRESHOLD = 0.5
DEFAULT_MIN_VISIBILITY = 0.25
MOSTLY_TRACKED_RATIO = 0.8
MOSTLY_LOST_RATIO = 0.2


def box_iou(boxes_a, boxes_b):
    """IoU matrix (N x M) of boxes given as rows (left, top, width, height)."""
    a = np.asarray(boxes_a, dtype=float).reshape(-1, 4)
    b = np.asarray(boxes_b, dtype=float).reshape(-1, 4)
    a_min, a_max = a[:, None, :2], a[:, None, :2] + a[:, None, 2:]
    b_min, b_max = b[None, :, :2], b[None, :, :2] + b[None, :, 2:]
    intersection = np.prod(np.maximum(np.minimum(a_max, b_max) - np.maximum(a_min, b_min), 0), axis=-1)
    area_a = np.prod(np.maximum(a_max - a_min, 0), axis=-1)
    area_b = np.prod(np.maximum(b_max - b_min, 0), axis=-1)
    union = area_a + area_b - intersection
    with np.errstate(divide='ignore', invalid='ignore'):
        iou = np.where(intersection > 0, intersection / np.where(union > 0, union, 1), 0.0)
    return iou


def max_matching_min_cost(costs):
    """Row/column pairs of a one-to-one assignment over the finite entries of `costs` (NaN = not
    allowed) with as many pairs as possible and, among those, the least total cost."""
    costs = np.asarray(costs, dtype=float)
    allowed = np.isfinite(costs)
    if not allowed.any():
        return np.empty(0, dtype=int), np.empty(0, dtype=int)
    # A forbidden edge costs more than any set of min(shape) allowed edges could save, so the
    # solver only takes one when no allowed edge is left for that row/column; those are dropped.
    largest = np.abs(costs[allowed]).max() + 1
    forbidden_cost = 2 * min(costs.shape) * largest + 1
    rows, cols = linear_sum_assignment(np.where(allowed, costs, forbidden_cost))
    keep = allowed[rows, cols]
    return rows[keep], cols[keep]


@dataclass(frozen=True)
class Match:
    """A ground-truth person and the track box matched to it in one frame."""
    frame: int
    gt_id: int
    track_id: int
    iou: float
    position_error: float  # metres, between the x,y,z floor points
    is_switch: bool


@dataclass
class FrameCounts:
    """CLEAR MOT events of one frame."""
    frame: int
    num_gt: int = 0
    num_matches: int = 0
    num_false_positives: int = 0
    num_misses: int = 0
    num_switches: int = 0
    num_ignored_gt: int = 0
    num_ignored_tracks: int = 0
    iou_sum: float = 0.0
    position_error_sum: float = 0.0

    @property
    def mean_position_error(self):
        return self.position_error_sum / self.num_matches if self.num_matches else math.nan


def _ratio(numerator, denominator):
    return numerator / denominator if denominator else math.nan


@dataclass
class ClearMotResult:
    """Totals of one sequence (or, from sum_results, of several). Rates are fractions, not %."""
    name: str = ''
    num_frames: int = 0
    num_gt: int = 0               # ground-truth person instances that count (visibility >= min)
    num_gt_tracks: int = 0        # distinct ground-truth identities among those
    num_predictions: int = 0      # track boxes, not counting those dropped on don't-care people
    num_matches: int = 0          # true positives, ID switches included
    num_false_positives: int = 0
    num_misses: int = 0
    num_switches: int = 0
    num_fragmentations: int = 0
    num_ignored_gt: int = 0       # don't-care ground-truth rows
    num_ignored_tracks: int = 0   # track boxes matched to don't-care rows
    iou_sum: float = 0.0
    position_error_sum: float = 0.0
    idtp: int = 0
    idfp: int = 0
    idfn: int = 0
    mostly_tracked: int = 0
    partially_tracked: int = 0
    mostly_lost: int = 0
    frames: list = field(default_factory=list, repr=False)   # FrameCounts per frame (one sequence)
    matches: list = field(default_factory=list, repr=False)  # Match per matched pair (one sequence)
    ignored_tracks: list = field(default_factory=list, repr=False)  # (frame, track id) on don't-care rows

    @property
    def motp(self):
        """Mean IoU of the matches."""
        return _ratio(self.iou_sum, self.num_matches)

    @property
    def mota(self):
        return 1.0 - _ratio(self.num_misses + self.num_false_positives + self.num_switches, self.num_gt)

    @property
    def false_positive_rate(self):
        """FP / GT."""
        return _ratio(self.num_false_positives, self.num_gt)

    @property
    def miss_rate(self):
        """FN / GT."""
        return _ratio(self.num_misses, self.num_gt)

    @property
    def mean_position_error(self):
        """Mean 3D distance (m) between matched ground-truth and track floor points."""
        return _ratio(self.position_error_sum, self.num_matches)

    @property
    def idf1(self):
        return _ratio(2 * self.idtp, self.num_gt + self.num_predictions)

    @property
    def idp(self):
        return _ratio(self.idtp, self.idtp + self.idfp)

    @property
    def idr(self):
        return _ratio(self.idtp, self.idtp + self.idfn)

    def to_dict(self):
        """Counts and metrics as plain numbers (no per-frame lists); NaN becomes None."""
        per_frame = ('frames', 'matches', 'ignored_tracks')
        values = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in per_frame}
        for name in ('motp', 'mota', 'false_positive_rate', 'miss_rate', 'mean_position_error',
                     'idf1', 'idp', 'idr'):
            values[name] = getattr(self, name)
        return {key: (None if isinstance(value, float) and math.isnan(value) else value)
                for key, value in values.items()}


_SUMMED_FIELDS = ('num_frames', 'num_gt', 'num_gt_tracks', 'num_predictions', 'num_matches',
                  'num_false_positives', 'num_misses', 'num_switches', 'num_fragmentations',
                  'num_ignored_gt', 'num_ignored_tracks', 'iou_sum', 'position_error_sum',
                  'idtp', 'idfp', 'idfn', 'mostly_tracked', 'partially_tracked', 'mostly_lost')


def sum_results(results, name='total'):
    """Several sequences as one: counts add up, so the metrics are instance-weighted (Table 3's total)."""
    total = ClearMotResult(name=name)
    for result in results:
        for key in _SUMMED_FIELDS:
            setattr(total, key, getattr(total, key) + getattr(result, key))
    return total


def _sorted_by_id(rows):
    return sorted(rows, key=lambda row: row.id)


def _boxes(rows):
    return np.array([row.box for row in rows], dtype=float).reshape(-1, 4)


def evaluate_sequence(ground_truth, tracks, name='', iou_threshold=DEFAULT_IOU_THRESHOLD,
                      min_visibility=DEFAULT_MIN_VISIBILITY, frames=None):
    """CLEAR MOT and ID metrics of one sequence.

    ground_truth, tracks: iterables of mot_files.MotRow (at most one row per id and frame).
    frames: optional frame indices of the sequence; frames with neither ground truth nor tracks
        count in num_frames only when listed here.
    """
    if not 0.0 < iou_threshold <= 1.0:
        raise ValueError(f'iou_threshold must be in (0, 1], got {iou_threshold}')
    gt_by_frame, tracks_by_frame = {}, {}
    for row in ground_truth:
        gt_by_frame.setdefault(row.frame, []).append(row)
    for row in tracks:
        tracks_by_frame.setdefault(row.frame, []).append(row)
    all_frames = set(gt_by_frame) | set(tracks_by_frame) | set(frames or ())

    result = ClearMotResult(name=name, num_frames=len(all_frames))
    last_track_of = {}       # gt id -> track id it was last matched to
    gt_frame_count = {}      # gt id -> frames it counts in
    gt_matched_frames = {}   # gt id -> [(frame, matched?)] in frame order
    track_frame_count = {}   # track id -> frames its box counts in
    pair_overlap_count = {}  # (gt id, track id) -> frames with IoU >= threshold

    for frame in sorted(all_frames):
        frame_rows = gt_by_frame.get(frame, [])
        gts = _sorted_by_id([row for row in frame_rows if row.visibility >= min_visibility])
        dont_care = _sorted_by_id([row for row in frame_rows if row.visibility < min_visibility])
        trks = _sorted_by_id(tracks_by_frame.get(frame, []))
        for kind, rows in (('ground truth', frame_rows), ('tracks', trks)):
            if len({r.id for r in rows}) != len(rows):
                raise ValueError(f'{kind} of frame {frame} hold an id twice')
        counts = FrameCounts(frame=frame, num_gt=len(gts), num_ignored_gt=len(dont_care))

        iou = box_iou(_boxes(gts), _boxes(trks))
        can_match = iou >= iou_threshold
        gt_taken = np.zeros(len(gts), dtype=bool)
        track_taken = np.zeros(len(trks), dtype=bool)
        track_index = {row.id: j for j, row in enumerate(trks)}
        pairs = []  # (gt index, track index, is_switch)

        # 1. Correspondences carried over from earlier frames, when still valid.
        for i, gt in enumerate(gts):
            j = track_index.get(last_track_of.get(gt.id))
            if j is not None and not track_taken[j] and can_match[i, j]:
                gt_taken[i] = track_taken[j] = True
                pairs.append((i, j, False))
        # 2. The rest by a Hungarian assignment on 1 - IoU.
        costs = np.where(can_match & ~gt_taken[:, None] & ~track_taken[None, :], 1.0 - iou, np.nan)
        for i, j in zip(*max_matching_min_cost(costs)):
            gt_id = gts[i].id
            is_switch = gt_id in last_track_of and last_track_of[gt_id] != trks[j].id
            gt_taken[i] = track_taken[j] = True
            pairs.append((i, j, is_switch))
        # 3. Unmatched tracks on don't-care people are dropped.
        free_tracks = np.flatnonzero(~track_taken)
        on_dont_care = np.zeros(len(trks), dtype=bool)
        if dont_care and free_tracks.size:
            dont_care_iou = box_iou(_boxes(dont_care), _boxes([trks[j] for j in free_tracks]))
            dont_care_costs = np.where(dont_care_iou >= iou_threshold, 1.0 - dont_care_iou, np.nan)
            _, cols = max_matching_min_cost(dont_care_costs)
            on_dont_care[free_tracks[cols]] = True

        for i, j, is_switch in pairs:
            gt, trk = gts[i], trks[j]
            error = float(np.linalg.norm(np.subtract(gt.position, trk.position)))
            last_track_of[gt.id] = trk.id
            result.matches.append(Match(frame, gt.id, trk.id, float(iou[i, j]), error, is_switch))
            counts.num_matches += 1
            counts.num_switches += int(is_switch)
            counts.iou_sum += float(iou[i, j])
            counts.position_error_sum += error
        counts.num_misses = int((~gt_taken).sum())
        counts.num_ignored_tracks = int(on_dont_care.sum())
        result.ignored_tracks.extend((frame, trks[j].id) for j in np.flatnonzero(on_dont_care))
        counts.num_false_positives = int((~track_taken & ~on_dont_care).sum())

        for i, gt in enumerate(gts):
            gt_frame_count[gt.id] = gt_frame_count.get(gt.id, 0) + 1
            gt_matched_frames.setdefault(gt.id, []).append(bool(gt_taken[i]))
        for j in np.flatnonzero(~on_dont_care):
            track_id = trks[j].id
            track_frame_count[track_id] = track_frame_count.get(track_id, 0) + 1
            for i in np.flatnonzero(can_match[:, j]):
                key = (gts[i].id, track_id)
                pair_overlap_count[key] = pair_overlap_count.get(key, 0) + 1

        result.frames.append(counts)
        result.num_gt += counts.num_gt
        result.num_matches += counts.num_matches
        result.num_false_positives += counts.num_false_positives
        result.num_misses += counts.num_misses
        result.num_switches += counts.num_switches
        result.num_ignored_gt += counts.num_ignored_gt
        result.num_ignored_tracks += counts.num_ignored_tracks
        result.iou_sum += counts.iou_sum
        result.position_error_sum += counts.position_error_sum

    result.num_gt_tracks = len(gt_frame_count)
    result.num_predictions = sum(track_frame_count.values())
    _add_identity_scores(result, gt_frame_count, track_frame_count, pair_overlap_count)
    _add_coverage_scores(result, gt_matched_frames)
    return result


def _add_identity_scores(result, gt_frame_count, track_frame_count, pair_overlap_count):
    """IDTP/IDFP/IDFN from the identity assignment with the most overlapping frames (Ristani)."""
    gt_ids, track_ids = sorted(gt_frame_count), sorted(track_frame_count)
    overlap = np.zeros((len(gt_ids), len(track_ids)))
    gt_row = {gt_id: i for i, gt_id in enumerate(gt_ids)}
    track_col = {track_id: j for j, track_id in enumerate(track_ids)}
    for (gt_id, track_id), count in pair_overlap_count.items():
        overlap[gt_row[gt_id], track_col[track_id]] = count
    rows, cols = linear_sum_assignment(overlap, maximize=True) if overlap.size else ([], [])
    result.idtp = int(overlap[rows, cols].sum()) if overlap.size else 0
    result.idfn = result.num_gt - result.idtp
    result.idfp = result.num_predictions - result.idtp


def _add_coverage_scores(result, gt_matched_frames):
    """Mostly tracked / partially tracked / mostly lost, and fragmentations (tracked -> missed
    transitions between a person's first and last match)."""
    for matched in gt_matched_frames.values():
        ratio = sum(matched) / len(matched)
        if ratio >= MOSTLY_TRACKED_RATIO:
            result.mostly_tracked += 1
        elif ratio >= MOSTLY_LOST_RATIO:
            result.partially_tracked += 1
        else:
            result.mostly_lost += 1
        if any(matched):
            first, last = matched.index(True), len(matched) - 1 - matched[::-1].index(True)
            span = matched[first:last + 1]
            result.num_fragmentations += sum(1 for before, now in zip(span, span[1:]) if before and not now)
