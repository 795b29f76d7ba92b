"""`benchmark_accuracy`: the paper's Table 3 and Table 6 on the built-in scenarios, and an ablation.

For each scenario (rendered once through the scenario cache) runs the deterministic offline
pipeline (`track_bag`: the same detector and tracker code as the nodelets) and the CLEAR MOT
evaluator, then prints markdown tables and writes them, with pictures, into
$RGBD_PT_ARTIFACTS/bench/accuracy (default ./artifacts/bench/accuracy).

    benchmark_accuracy [--scenarios simple complex obstacles three_sensors crossing side_by_side close_range]
                       [--frames N] [--no-ablation] [--generated evaluation|tuning|both|none] [--keep-generated]

Generated scenes (harness/scenario_generator.py): one scenario per seed, of two families (open
scenes; close-range scenes with people 0.6-2 m from a front camera). The evaluation seeds are only
ever scored; the tuning seeds are the ones to look at while changing the detector or the tracker.
A generated scene's bag is about 1 GB: the ones this run renders are deleted once scored (the seed
renders it again in seconds) unless --keep-generated.
Each family's table gives mean and worst MOTA per seed set (the close-range one also the share of
head-out-of-view boxes missed), its picture one bar per seed (generated_seeds.png,
generated_close_range_seeds.png).

Ablation (paper: "motion only, motion + detector confidence, all three terms"): the tracker's
association weights are switched off through `track_bag --set tracker.KEY=VALUE`. `crossing` and
`side_by_side` are the cases built for it: two people hidden together behind a cabinet, who turn
back or swap lanes there, so that motion alone predicts each one where the other comes out.
"""
import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

PKG = 'rgbd_people_tracking'
PAPER_TABLE3 = {'simple': (82.2, 95.8, 2.5, 1.6, 3), 'complex': (83.5, 90.9, 4.7, 4.4, 1),
                'obstacles': (83.3, 94.3, 4.7, 0.9, 3), 'three_sensors': (73.7, 71.8, 7.7, 20.0, 19)}
ABLATIONS = {
    'motion only': ['tracker.appearance_weight=0', 'tracker.detector_weight=0'],
    'motion + detector': ['tracker.appearance_weight=0'],
    'motion + detector + appearance': [],
}
ABLATION_CASES = ('crossing', 'side_by_side')  # built for it: pictures of who is where in each variant
# Close range (issue 13): people 0.6-2 m from a front camera, the head above the image. Scored on
# close_range (seed 132); close_range_tuning (seed 131) is what the truncated-person check was tuned on.
CLOSE_RANGE_CASES = ('close_range',)


def head_out_of_view_misses(ground_truth, result, frames, min_visibility=None):
    """(boxes, missed) among the counted ground-truth boxes clipped at the image's top row (the
    head, or its top, above the view) in the evaluated frames."""
    from .harness import clear_mot
    min_visibility = clear_mot.DEFAULT_MIN_VISIBILITY if min_visibility is None else min_visibility
    matched = {(m.frame, m.gt_id) for m in result.matches}
    in_frames = set(frames)
    cut = [row for row in ground_truth
           if row.frame in in_frames and row.visibility >= min_visibility and row.bb_top < 1.0]
    return len(cut), sum((row.frame, row.id) not in matched for row in cut)


def run_track_bag(bag, out, settings):
    command = ['rosrun', PKG, 'track_bag', str(bag), '--out', str(out), '--quiet']
    for setting in settings:
        command += ['--set', setting]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='benchmark_accuracy', description=__doc__.split('\n')[0])
    parser.add_argument('--scenarios', nargs='*',
                        default=['simple', 'complex', 'obstacles', 'three_sensors', *ABLATION_CASES,
                                 *CLOSE_RANGE_CASES])
    parser.add_argument('--frames', type=int, help='only the first N frames of each scenario')
    parser.add_argument('--no-ablation', action='store_true')
    parser.add_argument('--generated', choices=('evaluation', 'tuning', 'both', 'none'), default='evaluation',
                        help='generated scenes to score as well (default: the evaluation seeds)')
    parser.add_argument('--keep-generated', action='store_true',
                        help='keep the generated scenes this run renders in the scenario cache (about 1 GB each; '
                             'by default each is deleted once scored: the seed renders it again in seconds)')
    args = parser.parse_args(argv)

    from .harness import clear_mot, evaluate, mot_files, plots
    from .harness.scenario_cache import rendered_scenario

    out = Path(os.environ.get('RGBD_PT_ARTIFACTS', 'artifacts')) / 'bench' / 'accuracy'
    out.mkdir(parents=True, exist_ok=True)
    results, ablation, close_range = [], {}, []
    for index, name in enumerate(args.scenarios, start=1):
        print(f'[{index}/{len(args.scenarios)}] {name}: rendering (cached when unchanged)', file=sys.stderr, flush=True)
        scenario = rendered_scenario(name, frames=args.frames, progress=True)
        ground_truth = mot_files.read_ground_truth(scenario.ground_truth)
        frames = [f.frame for f in mot_files.read_frames_file(scenario.frames)]
        variants = ABLATIONS if not args.no_ablation else {'motion + detector + appearance': []}
        variant_tracks = {}
        for label, settings in variants.items():
            print(f'    tracking: {label}', file=sys.stderr, flush=True)
            tracks_path = out / f'{name}_{label.replace(" + ", "_").replace(" ", "_")}.tracks.txt'
            run_track_bag(scenario.bag, tracks_path, settings)
            variant_tracks[label] = mot_files.read_tracks(tracks_path)
            result = clear_mot.evaluate_sequence(ground_truth, variant_tracks[label], name=name, frames=frames)
            ablation.setdefault(name, {})[label] = result
            if not settings:
                results.append(result)
                if name in CLOSE_RANGE_CASES:
                    close_range.append((result, *head_out_of_view_misses(ground_truth, result, frames)))
                evaluate.main([str(scenario.ground_truth), str(tracks_path), '--name', name, '--frames',
                               str(scenario.frames), '--out', str(out / name)])
        if name in ABLATION_CASES and not args.no_ablation:
            picture = out / name / f'{name}_ablation.png'
            shown = ('motion only', 'motion + detector + appearance')
            plots.save_identity_timelines(picture, ground_truth,
                                          [(label, variant_tracks[label], ablation[name][label]) for label in shown],
                                          title=f'{name}: who is where, motion only vs all three terms')
            print(f'    wrote {picture}', file=sys.stderr, flush=True)

    lines = [] if not results else [
             '## Table 3 / Table 6: CLEAR MOT of the full tracker (offline `track_bag`, deterministic)', '',
             evaluate.format_table(results), '',
             '| sequence | paper MOTP % | paper MOTA % | paper FP % | paper FN % | paper ID sw |',
             '|---|---:|---:|---:|---:|---:|']
    for r in results:
        if r.name in PAPER_TABLE3:
            lines.append(f'| {r.name} | ' + ' | '.join(str(v) for v in PAPER_TABLE3[r.name]) + ' |')
    if ablation and not args.no_ablation:
        lines += ['', '## Ablation: association terms (MOTA % / ID switches)', '',
                  '| sequence | ' + ' | '.join(ABLATIONS) + ' |', '|---|' + '---:|' * len(ABLATIONS)]
        for name, by_label in ablation.items():
            cells = [f'{100 * by_label[label].mota:.1f} / {by_label[label].num_switches}' for label in ABLATIONS]
            lines.append(f'| {name} | ' + ' | '.join(cells) + ' |')
    if close_range:
        lines += ['', '## Close range: people 0.6-2 m from a front camera, the head out of view', '',
                  '| sequence | MOTA % | ID sw | head-out-of-view boxes | missed | missed % |',
                  '|---|---:|---:|---:|---:|---:|']
        for r, boxes, missed in close_range:
            share = 100.0 * missed / boxes if boxes else 0.0
            lines.append(f'| {r.name} | {100 * r.mota:.1f} | {r.num_switches} | {boxes} | {missed} | {share:.1f} |')
    if args.generated != 'none':
        lines += ['', *generated_scenes_report(args.generated, args.frames, out, args.keep_generated)]
    report = '\n'.join(lines) + '\n'
    (out / 'accuracy.md').write_text(report)
    print(report)
    print(f'written to {out}', file=sys.stderr)
    return 0


def generated_scenes_report(which, frames, out, keep_generated=True):
    """Score the generated scenes of the chosen seed set(s) of both families (the open scenes and
    the close-range ones); markdown lines and a picture per family."""
    from .harness import scenario_generator as generator

    families = [('Generated scenes', 'generated_seeds.png', False,
                 (('tuning', generator.TUNING_SEEDS), ('evaluation', generator.EVALUATION_SEEDS))),
                ('Generated close-range scenes (people 0.6-2 m from a front camera, the head out of view)',
                 'generated_close_range_seeds.png', True,
                 (('tuning', generator.CLOSE_RANGE_TUNING_SEEDS),
                  ('evaluation', generator.CLOSE_RANGE_EVALUATION_SEEDS)))]
    chosen = [[(label, seeds) for label, seeds in sets if which in (label, 'both') and seeds] for *_, sets in families]
    progress = {'done': 0, 'total': sum(len(seeds) for sets in chosen for _, seeds in sets)}
    lines = []
    for (title, picture, close_range, _), sets in zip(families, chosen):
        if not sets:
            continue
        lines += _generated_family_report(title, sets, frames, out, out / picture, close_range, progress,
                                          keep_generated)
    return lines


def _generated_family_report(title, sets, frames, out, picture, close_range, progress, keep_generated):
    from .harness import clear_mot, mot_files, plots
    from .harness.scenario_cache import rendered_scenario
    from .harness.scenario_generator import generated_scenario_file

    scored_sets, head_out = [], {}
    for label, seeds in sets:
        scored = []
        for seed in seeds:
            progress['done'] += 1
            print(f'[generated {progress["done"]}/{progress["total"]}] {label} seed {seed}: rendering (cached when '
                  'unchanged), tracking', file=sys.stderr, flush=True)
            scenario = rendered_scenario(str(generated_scenario_file(seed)), frames=frames, progress=False)
            tracks_path = out / f'generated_{seed}.tracks.txt'
            run_track_bag(scenario.bag, tracks_path, [])
            ground_truth = mot_files.read_ground_truth(scenario.ground_truth)
            evaluated = [f.frame for f in mot_files.read_frames_file(scenario.frames)]
            result = clear_mot.evaluate_sequence(ground_truth, mot_files.read_tracks(tracks_path),
                                                 name=f'generated_{seed}', frames=evaluated)
            scored.append((seed, result))
            head_out[seed] = head_out_of_view_misses(ground_truth, result, evaluated)
            if scenario.rendered and not keep_generated:
                shutil.rmtree(scenario.bag.parent, ignore_errors=True)  # a cache entry this run made
        scored_sets.append((label, scored))
    plots.save_seed_scores(picture, scored_sets,
                           title=f'{title.split(" (")[0]}: MOTA per seed (offline track_bag, defaults)')
    print(f'    wrote {picture}', file=sys.stderr, flush=True)

    def share(seeds):
        boxes = sum(head_out[s][0] for s in seeds)
        missed = sum(head_out[s][1] for s in seeds)
        return f'{100.0 * missed / boxes:.1f} ({missed}/{boxes})' if boxes else '-'

    extra = ' head-out-of-view missed % |' if close_range else ''
    lines = [f'## {title}', '', '(seeds never tuned on: `evaluation`; looked at while tuning: `tuning`)', '',
             '| seeds | scenes | mean MOTA % | worst MOTA % (seed) | mean MOTP % | FP % | FN % | ID sw |' + extra,
             '|---|---:|---:|---:|---:|---:|---:|---:|' + ('---:|' if close_range else '')]
    for label, scored in scored_sets:
        results = [r for _, r in scored]
        worst_seed, worst = min(scored, key=lambda item: item[1].mota)
        total_result = clear_mot.sum_results(results)
        mean_mota = 100 * sum(r.mota for r in results) / len(results)
        lines.append(f'| {label} {scored[0][0]}-{scored[-1][0]} | {len(scored)} | '
                     f'{mean_mota:.1f} | {100 * worst.mota:.1f} ({worst_seed}) | '
                     f'{100 * sum(r.motp for r in results) / len(results):.1f} | '
                     f'{100 * total_result.false_positive_rate:.1f} | {100 * total_result.miss_rate:.1f} | '
                     f'{total_result.num_switches} |' + (f' {share([s for s, _ in scored])} |' if close_range else ''))
    lines += ['', '| seed | set | people | MOTA % | FP % | FN % | ID sw |' + extra,
              '|---|---|---:|---:|---:|---:|---:|' + ('---:|' if close_range else '')]
    for label, scored in scored_sets:
        for seed, r in scored:
            lines.append(f'| {seed} | {label} | {r.num_gt_tracks} | {100 * r.mota:.1f} | '
                         f'{100 * r.false_positive_rate:.1f} | {100 * r.miss_rate:.1f} | {r.num_switches} |' +
                         (f' {share([seed])} |' if close_range else ''))
    return lines + ['']


if __name__ == '__main__':
    sys.exit(main())
