"""Pictures of an evaluation: top-view trajectories, per-frame errors, a contact sheet of frames,
identity timelines of tracker variants.

Figures are drawn with matplotlib's Agg canvas directly (no pyplot, so no global backend change and
no display needed); the contact sheet is drawn with OpenCV. All outputs are PNG files.
"""
import math
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .clear_mot import DEFAULT_MIN_VISIBILITY

_PALETTE = colormaps['tab10']


def id_colour(track_id):
    """An RGB colour (0..1 floats) per id, repeating every 10 ids."""
    return _PALETTE(int(track_id) % 10)[:3]


def _bgr(track_id):
    r, g, b = id_colour(track_id)
    return (int(255 * b), int(255 * g), int(255 * r))


def _save(figure, path):
    FigureCanvasAgg(figure)
    figure.savefig(str(path), dpi=100)


def _paths_by_id(rows):
    """{id: (frames, xs, ys)} in frame order."""
    by_id = {}
    for row in sorted(rows, key=lambda r: (r.id, r.frame)):
        by_id.setdefault(row.id, []).append(row)
    return {track_id: (np.array([r.frame for r in rs]), np.array([r.x for r in rs]), np.array([r.y for r in rs]))
            for track_id, rs in by_id.items()}


def _plot_paths(axes, paths, prefix, line_style):
    for track_id, (_, xs, ys) in paths.items():
        colour = id_colour(track_id)
        axes.plot(xs, ys, line_style, color=colour, linewidth=1.5, markersize=2)
        axes.plot(xs[:1], ys[:1], 'o', color=colour, markersize=5)
        axes.annotate(f'{prefix}{track_id}', (xs[-1], ys[-1]), color=colour, fontsize=8,
                      xytext=(3, 3), textcoords='offset points')


def save_trajectories(path, ground_truth, tracks, result=None, title=''):
    """Top view (x, y in the fixed frame) of ground-truth paths (left) and track paths (right, over
    the ground truth in grey). A dot marks where each path starts, the label where it ends."""
    figure = Figure(figsize=(12, 6))
    gt_axes = figure.add_subplot(1, 2, 1)
    track_axes = figure.add_subplot(1, 2, 2, sharex=gt_axes, sharey=gt_axes)
    gt_paths, track_paths = _paths_by_id(ground_truth), _paths_by_id(tracks)
    _plot_paths(gt_axes, gt_paths, 'gt ', '-')
    for _, xs, ys in gt_paths.values():
        track_axes.plot(xs, ys, '-', color='0.85', linewidth=4)
    _plot_paths(track_axes, track_paths, '', '.-')
    gt_axes.set_title(f'ground truth: {len(gt_paths)} people')
    summary = f'tracks: {len(track_paths)} ids'
    if result is not None and not math.isnan(result.mota):
        summary += f' (MOTA {100 * result.mota:.1f} %, ID sw {result.num_switches}, IDF1 {100 * result.idf1:.1f} %)'
    track_axes.set_title(summary)
    for axes in (gt_axes, track_axes):
        axes.set_xlabel('x (m)')
        axes.set_ylabel('y (m)')
        axes.set_aspect('equal', adjustable='box')
        axes.grid(True, linewidth=0.3)
    if title:
        figure.suptitle(f'{title}: top view')
    figure.tight_layout()
    _save(figure, path)


def save_identity_timelines(path, ground_truth, variants, title=''):
    """Who is where over time, one panel per tracker variant: the lateral position y of every track
    against the frame (one colour per track id) over the ground truth (grey), an x where the
    evaluator counted an ID switch. `variants`: [(label, tracks, result)]. Shows a swap of two
    people as tracks changing lanes."""
    figure = Figure(figsize=(6 * len(variants), 4.5))
    gt_paths = _paths_by_id(ground_truth)
    first = None
    for k, (label, tracks, result) in enumerate(variants):
        axes = figure.add_subplot(1, len(variants), k + 1, sharex=first, sharey=first)
        first = first or axes
        for frames, _, ys in gt_paths.values():
            axes.plot(frames, ys, '-', color='0.85', linewidth=5)
        for track_id, (frames, _, ys) in _paths_by_id(tracks).items():
            axes.plot(frames, ys, '.', color=id_colour(track_id), markersize=3, label=f'track {track_id}')
        position = {(r.frame, r.id): r.y for r in tracks}
        switches = [m for m in result.matches if m.is_switch]
        axes.plot([m.frame for m in switches], [position[(m.frame, m.track_id)] for m in switches], 'kx',
                  markersize=10, markeredgewidth=2, label='ID switch')
        axes.set_title(f'{label}: ID sw {result.num_switches}, MOTA {100 * result.mota:.1f} %')
        axes.set_xlabel('frame')
        axes.set_ylabel('y (m)')
        axes.grid(True, linewidth=0.3)
        axes.legend(fontsize=7, loc='best')
    if title:
        figure.suptitle(title)
    figure.tight_layout()
    _save(figure, path)


def save_frame_errors(path, result, title=''):
    """Per frame: people counted and matched; misses, false positives and ID switches; 3D error."""
    # Frames in neither file have no people and no errors: fill them in so steps do not bridge gaps.
    first = min((f.frame for f in result.frames), default=1)
    frames = np.arange(first, max((f.frame for f in result.frames), default=0) + 1)
    by_frame = {f.frame: f for f in result.frames}
    figure = Figure(figsize=(12, 8))
    count_axes = figure.add_subplot(3, 1, 1)
    error_axes = figure.add_subplot(3, 1, 2, sharex=count_axes)
    distance_axes = figure.add_subplot(3, 1, 3, sharex=count_axes)
    if frames.size:
        def column(name):
            return np.array([getattr(by_frame[f], name) if f in by_frame else 0 for f in frames])
        count_axes.step(frames, column('num_gt'), where='mid', color='k', label='ground truth')
        count_axes.step(frames, column('num_matches'), where='mid', color='tab:green', label='matched')
        error_axes.step(frames, column('num_misses'), where='mid', color='tab:red', label='FN (missed)')
        error_axes.step(frames, column('num_false_positives'), where='mid', color='tab:orange', label='FP')
        switches = column('num_switches')
        switch_frames = frames[switches > 0]
        error_axes.plot(switch_frames, switches[switches > 0], 'v', color='tab:purple', markersize=8,
                        label=f'ID switch ({int(switches.sum())})')
        distance = np.array([by_frame[f].mean_position_error if f in by_frame else math.nan for f in frames])
        distance_axes.plot(frames, distance, '.', color='tab:blue', markersize=3, label='mean of the frame')
        if not math.isnan(result.mean_position_error):
            distance_axes.axhline(result.mean_position_error, color='tab:blue', linestyle='--', linewidth=1,
                                  label=f'sequence mean {result.mean_position_error:.3f} m')
    count_axes.set_ylabel('people')
    error_axes.set_ylabel('errors')
    distance_axes.set_ylabel('3D error (m)')
    distance_axes.set_xlabel('frame')
    for axes in (count_axes, error_axes, distance_axes):
        axes.grid(True, linewidth=0.3)
        if axes.get_legend_handles_labels()[0]:
            axes.legend(loc='upper right', fontsize=8)
    heading = f'{title}: ' if title else ''
    if not math.isnan(result.mota):
        heading += (f'MOTA {100 * result.mota:.1f} %, MOTP {100 * result.motp:.1f} %, '
                    f'FP {100 * result.false_positive_rate:.1f} %, FN {100 * result.miss_rate:.1f} %, '
                    f'ID sw {result.num_switches}')
    figure.suptitle(heading)
    figure.tight_layout()
    _save(figure, path)


def choose_contact_frames(result, count=12):
    """Up to `count` frames: half the frames with the most errors (FN + FP + ID switches), the rest
    spread evenly over the sequence; in frame order."""
    frames = [f.frame for f in result.frames]
    if len(frames) <= count:
        return frames
    by_errors = sorted((f for f in result.frames if f.num_misses + f.num_false_positives + f.num_switches),
                       key=lambda f: (-(f.num_misses + f.num_false_positives + f.num_switches), f.frame))
    chosen = {f.frame for f in by_errors[:count // 2]}
    rest = [frame for frame in frames if frame not in chosen]
    spacing = len(rest) / (count - len(chosen))
    chosen |= {rest[int(i * spacing)] for i in range(count - len(chosen))}
    return sorted(chosen)


def _frame_annotation(result, frame):
    matched = {m.gt_id: m for m in result.matches if m.frame == frame}
    matched_tracks = {m.track_id for m in matched.values()}
    ignored = {track_id for f, track_id in result.ignored_tracks if f == frame}
    counts = next((f for f in result.frames if f.frame == frame), None)
    return matched, matched_tracks, ignored, counts


def annotate_frame(image, frame, ground_truth, tracks, result, min_visibility=DEFAULT_MIN_VISIBILITY, scale=1.0):
    """A copy of a BGR image (already resized by `scale`) with the frame's boxes drawn: ground truth
    green when matched, red when missed, grey when don't care; track boxes in their id's colour,
    labelled FP when false positives and marked * on an ID switch."""
    import cv2
    canvas = image.copy()
    matched, matched_tracks, ignored, _ = _frame_annotation(result, frame)
    switched_tracks = {m.track_id for m in matched.values() if m.is_switch}

    def rectangle(row, colour, thickness):
        x0, y0 = int(round(row.bb_left * scale)), int(round(row.bb_top * scale))
        x1, y1 = int(round((row.bb_left + row.bb_width) * scale)), int(round((row.bb_top + row.bb_height) * scale))
        cv2.rectangle(canvas, (x0, y0), (x1, y1), colour, thickness)
        return x0, y0, x1, y1

    def label(text, origin, colour):
        cv2.putText(canvas, text, origin, cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(canvas, text, origin, cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA)

    for row in (r for r in ground_truth if r.frame == frame):
        if row.visibility < min_visibility:
            colour = (160, 160, 160)
        else:
            colour = (0, 200, 0) if row.id in matched else (0, 0, 255)
        x0, _, _, y1 = rectangle(row, colour, 2)
        label(f'gt{row.id}', (x0 + 2, min(y1 - 3, canvas.shape[0] - 3)), colour)
    for row in (r for r in tracks if r.frame == frame):
        colour = (160, 160, 160) if row.id in ignored else _bgr(row.id)
        x0, y0, _, _ = rectangle(row, colour, 1)
        text = f'{row.id}'
        if row.id in switched_tracks:
            text += '*'
        elif row.id not in matched_tracks and row.id not in ignored:
            text += ' FP'
        label(text, (x0 + 2, max(y0 - 4, 10)), colour)
    return canvas


def save_contact_sheet(path, frames, images, ground_truth, tracks, result, min_visibility=DEFAULT_MIN_VISIBILITY,
                       columns=4, thumbnail_size=320, title=''):
    """A grid of annotated frames. images: a callable frame -> BGR image (or None), or the path of a
    scenario bag (read with evaluate.BagImageSource)."""
    import cv2
    if isinstance(images, (str, Path)):
        from .evaluate import BagImageSource
        images = BagImageSource(images)
        images.preload(frames)
    cells = []
    for frame in frames:
        image = images(frame)
        _, _, _, counts = _frame_annotation(result, frame)
        if image is None:
            cell = np.full((thumbnail_size * 3 // 4, thumbnail_size, 3), 90, np.uint8)
            cv2.putText(cell, 'no image', (10, 40), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (255, 255, 255), 1, cv2.LINE_AA)
        else:
            if image.ndim == 2:
                image = cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
            scale = thumbnail_size / max(image.shape[:2])
            small = cv2.resize(image, (round(image.shape[1] * scale), round(image.shape[0] * scale)),
                               interpolation=cv2.INTER_AREA)
            cell = annotate_frame(small, frame, ground_truth, tracks, result, min_visibility, scale)
        caption = f'frame {frame}'
        if counts is not None:
            caption += f'  FN {counts.num_misses}  FP {counts.num_false_positives}  IDSW {counts.num_switches}'
        strip = np.full((22, cell.shape[1], 3), 30, np.uint8)
        cv2.putText(strip, caption, (4, 15), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (255, 255, 255), 1, cv2.LINE_AA)
        cells.append(np.vstack([strip, cell]))
    if not cells:
        cells.append(np.full((100, thumbnail_size, 3), 90, np.uint8))
    height = max(c.shape[0] for c in cells)
    width = max(c.shape[1] for c in cells)
    padded = [cv2.copyMakeBorder(c, 0, height - c.shape[0], 0, width - c.shape[1], cv2.BORDER_CONSTANT,
                                 value=(255, 255, 255)) for c in cells]
    padded += [np.full((height, width, 3), 255, np.uint8)] * (-len(padded) % columns)
    rows = [np.hstack(padded[i:i + columns]) for i in range(0, len(padded), columns)]
    sheet = np.vstack(rows)
    legend = np.full((26, sheet.shape[1], 3), 255, np.uint8)
    cv2.putText(legend, f'{title + ": " if title else ""}ground truth green = matched, red = missed, '
                'grey = don\'t care; tracks in id colour, FP = false positive, * = ID switch',
                (6, 17), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    if not cv2.imwrite(str(path), np.vstack([sheet, legend])):
        raise OSError(f'cannot write {path}')


def save_seed_scores(path, scored_sets, title=''):
    """MOTA per generated scenario: one bar per seed, a group per seed set (tuning, evaluation), the
    set's mean as a dashed line. scored_sets: [(label, [(seed, ClearMotResult)])]."""
    figure = Figure(figsize=(12, 4))
    axes = figure.add_subplot(1, 1, 1)
    position, ticks, labels = 0, [], []
    for colour, (label, scored) in zip(('tab:grey', 'tab:blue'), scored_sets):
        start = position
        for seed, result in scored:
            axes.bar(position, 100 * result.mota, color=colour)
            ticks.append(position)
            labels.append(str(seed))
            position += 1
        if scored:
            mean = 100 * sum(r.mota for _, r in scored) / len(scored)
            axes.hlines(mean, start - 0.4, position - 0.6, colors=colour, linestyles='--',
                        label=f'{label}: mean {mean:.1f} %, worst {100 * min(r.mota for _, r in scored):.1f} %')
        position += 1
    axes.set_xticks(ticks)
    axes.set_xticklabels(labels, rotation=90, fontsize=8)
    axes.set_xlabel('seed')
    axes.set_ylabel('MOTA %')
    axes.set_ylim(min([0.0] + [100 * r.mota for _, scored in scored_sets for _, r in scored]), 100)
    axes.grid(True, axis='y', linewidth=0.3)
    if axes.get_legend_handles_labels()[0]:
        axes.legend(loc='lower right', fontsize=8)
    figure.suptitle(title)
    figure.tight_layout()
    _save(figure, path)
