"""`benchmark_architecture`: the paper's architecture figures measured on this machine.

    rosrun rgbd_people_tracking benchmark_architecture [--out DIR] [--tables 2,1,5] [--frames N]

- Table 2: detector frame rate, nodes vs nodelets, at VGA, QVGA and QQVGA depth, driven by a bag
  played at a fixed 30 Hz (test/tooling/scenarios/benchmark/five_people.yaml: five people in view). The sensor side
  is depth + RGB images turned into the cloud by depth_image_proc inside the graph (in the manager
  with nodelets, its own process with nodes), as a driver would. Reports the achieved rate, dropped
  frames and the latency from the sensor stamp to /tracker/results.
- Zero copy: with nodelets, the voxel filter, detector and tracker log the address of each message
  they publish / receive (logger ros.rgbd_people_tracking.zero_copy at DEBUG); the same address on
  both sides of a hop means the subscriber got the publisher's object, not a copy.
- Table 1: bytes per second of every topic of the graph (a raw-bytes subscriber on each, in runs of
  their own because subscribing makes the nodelets serialize).
- Table 5: one stream vs three streams on one host vs three streams on three virtual hosts (network
  namespaces; needs root): detector and tracker rates, on the three_sensors scenario (QVGA depth), and
  three VGA streams into one manager (registered depth images in), with the manager's CPU use:
  played by rosbag play (another process: every frame serialized, sent over TCP and deserialized),
  and played inside the manager (tooling's manager_with_player), as camera driver nodelets in the
  manager feed it on a robot (the paper's setup: driver, detector and tracker in one manager).
- Soak (--soak-minutes N): five people at VGA, the bag looped for N minutes into one manager; the
  manager's resident memory sampled every 5 s, its growth reported in MB/min (after a 1-minute warm-up).

Prints markdown tables, writes them to DIR/architecture_benchmark.md with metrics.json and plots
(table1_bandwidth.png, table2_detector_rate.png, table5_streams.png). DIR defaults to
$RGBD_PT_ARTIFACTS/architecture_benchmark (or artifacts/architecture_benchmark in the repository).
All runs share the machine with whatever else runs on it: the load average is printed with the tables.
"""
import argparse
import json
import math
import os
import re
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .graph_runs import run_scenario
from .latency_probe import latencies_ms
from .process_usage import ProcessSampler
from .topic_bandwidth import TrafficCounter
from .virtual_hosts import VirtualHosts, network_namespaces_available

REPO = Path(__file__).resolve().parents[4]
BENCHMARK_SCENARIO = REPO / 'test' / 'tooling' / 'scenarios' / 'benchmark' / 'five_people.yaml'
RESOLUTIONS = ('vga', 'qvga', 'qqvga')
INPUT_RATE = 30.0
PAPER_TABLE2 = {('nodes', 'vga'): 14.5, ('nodelets', 'vga'): 18.3, ('nodes', 'qvga'): 21.7,
                ('nodelets', 'qvga'): 24.8, ('nodes', 'qqvga'): 28.1, ('nodelets', 'qqvga'): 29.9}
PAPER_TABLE1 = {'/camera/depth_registered/points': {'vga': 148, 'qvga': 37, 'qqvga': 9.3},
                '/camera/rgb/image_color/compressed': 1.1, '/camera/voxel_grid/output': 8.1,
                '/detector/output': 30}
PAPER_TABLE5 = {'one stream': (28, 26), 'three streams, one host': (20, 15),
                'three streams, three hosts': (58, 31)}
ZERO_COPY_LOGGER = 'ros.rgbd_people_tracking.zero_copy'
_ZERO_COPY_LINE = re.compile(r'(voxel_filter: publish cloud|people_detector: receive cloud|'
                             r'people_detector: publish detections|tracker: receive detections) (\S+) stamp (\d+)')
HOPS = (('voxel_grid/output', 'voxel_filter: publish cloud', 'people_detector: receive cloud'),
        ('/detector/output', 'people_detector: publish detections', 'tracker: receive detections'))


# --- measurements ------------------------------------------------------------------------------------

@dataclass
class RateResult:
    """One graph run: frames in and out, rates at the fixed input rate, latency."""
    label: str
    input_frames: int
    detector_frames: int = 0
    tracker_frames: int = 0
    per_sensor: dict = field(default_factory=dict)
    latency_ms: list = field(default_factory=list)   # sensor -> /tracker/results (wall clock), per frame
    wall_seconds: float = 0.0
    error: str = ''
    runs: int = 1
    run_fps: list = field(default_factory=list)      # detector fps of each run when combined
    manager_cpu_seconds: float = float('nan')         # CPU time the nodelet manager used during the run

    @property
    def input_seconds(self):
        """How long the input played (every sensor at INPUT_RATE)."""
        return self.input_frames / max(len(self.per_sensor), 1) / INPUT_RATE

    def fps(self, frames):
        """Frames handled per second of input (the rate a stage sustains at the given input)."""
        return frames / self.input_seconds if self.input_seconds else 0.0

    def latency(self, percentile):
        return float(np.percentile(self.latency_ms, percentile)) if self.latency_ms else float('nan')

    def manager_cpu_percent(self):
        """The manager's CPU time per second of input, in % of one core (200 % = both cores here)."""
        return 100.0 * self.manager_cpu_seconds / self.input_seconds if self.input_seconds else float('nan')

    def fps_text(self):
        """Detector fps, with the spread over repeated runs."""
        text = f'{self.fps(self.detector_frames):.1f}'
        if len(self.run_fps) > 1:
            text += f' ({min(self.run_fps):.1f} to {max(self.run_fps):.1f})'
        return text

    @staticmethod
    def combine(results):
        """Repeated runs of one configuration as one result: frames summed, latencies pooled."""
        ok = [r for r in results if not r.error]
        if not ok:
            return results[0]
        combined = RateResult(ok[0].label, sum(r.input_frames for r in ok),
                              detector_frames=sum(r.detector_frames for r in ok),
                              tracker_frames=sum(r.tracker_frames for r in ok),
                              per_sensor={k: sum(r.per_sensor.get(k, 0) for r in ok) for k in ok[0].per_sensor},
                              latency_ms=[x for r in ok for x in r.latency_ms],
                              wall_seconds=sum(r.wall_seconds for r in ok), runs=len(ok),
                              run_fps=[r.fps(r.detector_frames) for r in ok],
                              manager_cpu_seconds=sum(r.manager_cpu_seconds for r in ok))
        failed = [r.error for r in results if r.error]
        if failed:
            combined.label += f' ({len(failed)} of {len(results)} runs failed: {failed[0]})'
        return combined


def frames_per_sensor(scenario, cameras):
    from ..harness import mot_files
    frames = mot_files.read_frames_file(scenario.frames)
    return {c: sum(1 for f in frames if f.namespace == c) for c in cameras}


def latency_probe(work, cameras):
    """A latency_probe process for run_scenario(probes=...), and where it writes."""
    out = Path(work) / 'arrivals.json'
    return ('latency_probe', [sys.executable, '-m', f'{__package__}.latency_probe', '--cameras', *cameras,
                              '--out', str(out)]), out


def rate_result(label, scenario, cameras, run, arrivals_file):
    inputs = frames_per_sensor(scenario, cameras)
    result = RateResult(label, sum(inputs.values()), per_sensor=dict.fromkeys(cameras, 0),
                        wall_seconds=run.wall_seconds)
    recorded = run.run
    result.detector_frames = recorded.detection_frames()
    result.tracker_frames = len(recorded.tracks)
    result.per_sensor = {c: recorded.detection_frames(f'{c}_rgb_optical_frame') for c in cameras}
    result.latency_ms = latencies_ms(json.loads(Path(arrivals_file).read_text()), cameras)
    return result


def zero_copy_hops(log_text):
    """Per hop: (frames seen on both sides, frames with the same address on both sides)."""
    seen = {}
    for what, address, stamp in _ZERO_COPY_LINE.findall(log_text):
        seen.setdefault(what, {})[stamp] = address
    hops = {}
    for topic, publish, receive in HOPS:
        sent, received = seen.get(publish, {}), seen.get(receive, {})
        both = set(sent) & set(received)
        hops[topic] = (len(both), sum(1 for s in both if sent[s] == received[s]),
                       next(((sent[s], received[s]) for s in sorted(both)), None))
    return hops


def zero_copy_environment(work_dir):
    Path(work_dir).mkdir(parents=True, exist_ok=True)
    config = Path(work_dir) / 'rosconsole_zero_copy.config'
    config.write_text('log4j.logger.ros=INFO\nlog4j.logger.ros.roscpp.superdebug=WARN\n'
                      f'log4j.logger.{ZERO_COPY_LOGGER}=DEBUG\n')
    return {'ROSCONSOLE_CONFIG_FILE': str(config)}


# --- the runs ------------------------------------------------------------------------------------------

def measure_table2(out_dir, frames, repeats, log):
    """Each configuration `repeats` times, the configurations interleaved so that the machine's other
    load spreads over all of them."""
    from ..harness.scenario_cache import rendered_scenario
    scenarios = {}
    for resolution in RESOLUTIONS:
        log(f'rendering {BENCHMARK_SCENARIO.name} at {resolution} (cached after the first time)')
        scenarios[resolution] = rendered_scenario(BENCHMARK_SCENARIO, frames=frames, resolution=resolution)
    runs, zero_copy = {}, {}
    for repeat in range(repeats):
        for resolution in RESOLUTIONS:
            for mode in ('nodes', 'nodelets'):
                label = f'{mode} {resolution}'
                work = out_dir / 'runs' / f'table2_{mode}_{resolution}_run{repeat + 1}'
                log(f'Table 2: {label}, run {repeat + 1} of {repeats}')
                try:
                    probe, arrivals = latency_probe(work, ['camera'])
                    run = run_scenario(scenarios[resolution], work, ['camera'], use_nodelets=(mode == 'nodelets'),
                                       extra_args={'depth_images': 'true'}, graph_env=zero_copy_environment(work),
                                       probes=[probe])
                    result = rate_result(label, scenarios[resolution], ['camera'], run, arrivals)
                    hops = zero_copy_hops((run.log_dir / 'graph.log').read_text(errors='replace'))
                    for topic, (both, same, example) in hops.items():
                        total = zero_copy.setdefault((mode, resolution), {}).get(topic, (0, 0, None))
                        zero_copy[(mode, resolution)][topic] = (total[0] + both, total[1] + same, total[2] or example)
                except Exception as err:  # one failed run should not cost the others
                    result = RateResult(label, frames, error=_short_error(err))
                    log(traceback.format_exc())
                runs.setdefault((mode, resolution), []).append(result)
    return {key: RateResult.combine(results) for key, results in runs.items()}, zero_copy


def measure_table1(out_dir, frames, log):
    from ..harness.scenario_cache import rendered_scenario
    traffic = {}
    for resolution in RESOLUTIONS:
        scenario = rendered_scenario(BENCHMARK_SCENARIO, frames=frames, resolution=resolution)
        work = out_dir / 'runs' / f'table1_{resolution}'
        counts = work / 'traffic.json'
        log(f'Table 1: bandwidth at {resolution}')
        try:
            run_scenario(scenario, work, ['camera'], extra_args={'depth_images': 'true'},
                         extra_input_topics=['/camera/rgb/image_color/compressed'],
                         probes=[('bandwidth', [sys.executable, '-m', f'{__package__}.topic_bandwidth',
                                                '--out', str(counts)])])
            traffic[resolution] = TrafficCounter.from_json(counts.read_text())
        except Exception as err:
            traffic[resolution] = _short_error(err)
            log(traceback.format_exc())
    return traffic


MANAGER_NODE = '/rgbd_people_tracking_manager'   # multi_sensor.launch's default manager name


def sample_manager(ros, notes):
    """run_scenario(during_play=...): sample the (one-host) nodelet manager while the bag plays."""
    notes['manager'] = ProcessSampler(ros.node_pid(MANAGER_NODE), interval=0.5).start()


def measure_table5(out_dir, frames, repeats, log):
    from ..harness.scenario_cache import rendered_scenario
    scenarios = {'qvga': rendered_scenario('three_sensors', frames=frames),
                 'vga': rendered_scenario('three_sensors', frames=frames, resolution='vga')}
    cameras = ['cam1', 'cam2', 'cam3']
    # (label, sensors, on three hosts, depth resolution, bag played inside the manager)
    setups = [('one stream', ['cam1'], False, 'qvga', False),
              ('three streams, one host', cameras, False, 'qvga', False),
              ('three streams, three hosts', cameras, True, 'qvga', False),
              ('three VGA streams, one host', cameras, False, 'vga', False),
              ('three VGA streams, one host, sensors in the manager', cameras, False, 'vga', True)]
    runs = {}
    for repeat in range(repeats):
        for label, streams, distributed, resolution, in_manager in setups:
            scenario = scenarios[resolution]
            work = out_dir / 'runs' / ('table5_' + label.replace(', ', '_').replace(' ', '_') + f'_run{repeat + 1}')
            log(f'Table 5: {label}, run {repeat + 1} of {repeats}')
            try:
                work.mkdir(parents=True, exist_ok=True)
                probe, arrivals = latency_probe(work, streams)
                if distributed:
                    available, why = network_namespaces_available()
                    if not available:
                        raise RuntimeError(f'skipped: {why}')
                    with VirtualHosts(streams, work / 'net') as hosts:
                        run = run_scenario(scenario, work, streams, hosts=hosts, extra_args={'depth_images': 'true'},
                                           probes=[probe])
                else:
                    run = run_scenario(scenario, work, streams, extra_args={'depth_images': 'true'}, probes=[probe],
                                       during_play=sample_manager, player_in_manager=in_manager)
                result = rate_result(label, scenario, streams, run, arrivals)
                if 'manager' in run.notes:
                    sampler = run.notes['manager']
                    sampler.stop()
                    result.manager_cpu_seconds = sampler.samples[-1][1] - sampler.samples[0][1]
            except Exception as err:
                result = RateResult(label, 0, error=_short_error(err))
                log(traceback.format_exc())
            runs.setdefault(label, []).append(result)
    return {label: RateResult.combine(results) for label, results in runs.items()}


SOAK_SAMPLE_SECONDS = 5.0
SOAK_WARM_UP_SECONDS = 60.0


def measure_soak(out_dir, minutes, log):
    """Five people at VGA (depth images in), the bag looped for `minutes` into one manager; returns
    the manager's RSS samples and growth. Each loop jumps the clock back, as a looped bag does."""
    from ..harness.scenario_cache import rendered_scenario
    from .graph_runs import input_topics, launch_graph, subscribed_when_ready
    from .ros_session import RosSession
    scenario = rendered_scenario(BENCHMARK_SCENARIO, frames=150, resolution='vga')
    work = out_dir / 'runs' / 'soak'
    work.mkdir(parents=True, exist_ok=True)
    with RosSession(work) as ros:
        launches = launch_graph(ros, ['camera'], extra_args={'depth_images': 'true', 'output': 'log'})
        ros.wait_for_subscriptions(subscribed_when_ready(['camera'], depth_images=True), watch=launches)
        sampler = ProcessSampler(ros.node_pid(MANAGER_NODE), interval=SOAK_SAMPLE_SECONDS).start()
        player = ros.start('player', ['rosbag', 'play', '--clock', '--quiet', '--loop', str(scenario.bag),
                                      '--topics', *input_topics(['camera'], depth_images=True), '__name:=player'])
        for minute in range(int(math.ceil(minutes))):
            time.sleep(min(60.0, 60.0 * (minutes - minute)))
            low, high = sampler.rss_range()
            log(f'soak: {minute + 1} of {math.ceil(minutes)} min, manager RSS {low:.0f}-{high:.0f} MB')
            for process in launches + [player]:
                if not process.running():
                    raise RuntimeError(f'{process.name} exited during the soak; log {process.log_path}')
        player.stop(timeout=10.0)
        sampler.stop()
    low, high = sampler.rss_range()
    return {'minutes': minutes, 'rss_mb_min': low, 'rss_mb_max': high,
            'rss_mb_per_minute': sampler.rss_mb_per_minute(skip_seconds=SOAK_WARM_UP_SECONDS),
            'cpu_percent': sampler.cpu_percent(), 'samples': sampler.samples}


def soak_markdown(soak):
    return ('| looped run | manager RSS (MB) min / max | RSS growth after 1 min (MB/min) | manager CPU % of a core |\n'
            '|---|---:|---:|---:|\n'
            f'| five people, VGA depth images, {soak["minutes"]:g} min | {soak["rss_mb_min"]:.0f} / '
            f'{soak["rss_mb_max"]:.0f} | {soak["rss_mb_per_minute"]:+.3f} | {soak["cpu_percent"]:.0f} |')


def _short_error(err):
    return f'{type(err).__name__}: {str(err).splitlines()[0][:200] if str(err) else ""}'


# --- tables --------------------------------------------------------------------------------------------

def _number(value, digits=1):
    return '-' if value is None or (isinstance(value, float) and not np.isfinite(value)) else f'{value:.{digits}f}'


def table2_markdown(results):
    lines = ['| depth | mode | input (all runs) | achieved fps (spread over runs) | dropped | tracker fps | '
             'latency median / p95 (ms) | paper fps |', '|---|---|---:|---:|---:|---:|---:|---:|']
    for resolution in RESOLUTIONS:
        for mode in ('nodes', 'nodelets'):
            r = results.get((mode, resolution))
            if r is None:
                continue
            paper = PAPER_TABLE2[(mode, resolution)]
            if r.error:
                lines.append(f'| {resolution.upper()} | {mode} | {INPUT_RATE:.0f} Hz | failed: {r.error} | | | | '
                             f'{paper} |')
                continue
            note = r.label[len(f'{mode} {resolution}'):]  # failed runs, if any
            lines.append(f'| {resolution.upper()} | {mode}{note} | {r.input_frames} frames at {INPUT_RATE:.0f} Hz | '
                         f'{r.fps_text()} | {r.input_frames - r.detector_frames} | '
                         f'{r.fps(r.tracker_frames):.1f} | {_number(r.latency(50), 0)} / {_number(r.latency(95), 0)} | '
                         f'{paper} |')
    return '\n'.join(lines)


def zero_copy_markdown(zero_copy):
    lines = ['| depth | mode | hop | frames logged by both sides | same address | example (published -> received) |',
             '|---|---|---|---:|---:|---|']
    for (mode, resolution), hops in sorted(zero_copy.items(), key=lambda kv: (RESOLUTIONS.index(kv[0][1]), kv[0][0])):
        for topic, (both, same, example) in hops.items():
            shown = f'{example[0]} -> {example[1]}' if example else '-'
            lines.append(f'| {resolution.upper()} | {mode} | {topic} | {both} | {same} | {shown} |')
    return '\n'.join(lines)


GRAPH_TOPICS = ['/camera/depth_registered/image_raw', '/camera/rgb/image_color', '/camera/rgb/image_color/compressed',
                '/camera/rgb/camera_info', '/camera/depth_registered/camera_info', '/camera/depth_registered/points',
                '/camera/voxel_grid/output', '/detector/output', '/tracker/results', '/tracker/markers',
                '/tracker/image', '/diagnostics', '/tf', '/tf_static']


def _traffic_row_order(topic):
    return (GRAPH_TOPICS.index(topic) if topic in GRAPH_TOPICS else len(GRAPH_TOPICS), topic)


def table1_markdown(traffic):
    """One row per topic of the data flow; the ROS plumbing (dynamic_reconfigure, nodelet bonds,
    rosout) summed in a last row."""
    measured = {r: t for r, t in traffic.items() if isinstance(t, dict)}
    everything = {topic for t in measured.values() for topic in t}
    topics = sorted(everything & set(GRAPH_TOPICS), key=_traffic_row_order)
    plumbing = sorted(everything - set(GRAPH_TOPICS))
    header = '| topic | ' + ' | '.join(f'{r.upper()} MB/s' for r in RESOLUTIONS) + \
             ' | QVGA message | QVGA rate (Hz) | paper MB/s |'
    lines = [header, '|---|' + '---:|' * (len(RESOLUTIONS) + 3)]
    if plumbing:
        totals = [sum(t.bandwidth for topic, t in measured.get(r, {}).items() if topic in plumbing) / 1e6
                  for r in RESOLUTIONS]
        plumbing_row = (f'| other ({len(plumbing)} topics: parameter updates, nodelet bonds, rosout) | ' +
                        ' | '.join(_number(v, 3) for v in totals) + ' | | | |')
    for topic in topics:
        cells = []
        for resolution in RESOLUTIONS:
            t = measured.get(resolution, {}).get(topic)
            cells.append(_number(t.bandwidth / 1e6, 3) if t else '-')
        qvga = measured.get('qvga', {}).get(topic)
        size = f'{qvga.mean_size / 1e3:.1f} kB' if qvga else '-'
        rate = _number(qvga.rate, 1) if qvga else '-'
        paper = PAPER_TABLE1.get(topic, '')
        if isinstance(paper, dict):
            paper = ' / '.join(str(paper[r]) for r in RESOLUTIONS)
        lines.append(f'| {topic} | ' + ' | '.join(cells) + f' | {size} | {rate} | {paper} |')
    if plumbing:
        lines.append(plumbing_row)
    for resolution, failure in traffic.items():
        if not isinstance(failure, dict):
            lines.append(f'| ({resolution} run failed: {failure}) |' + ' |' * (len(RESOLUTIONS) + 3))
    return '\n'.join(lines)


def table5_markdown(results):
    lines = ['| configuration | detector fps, all sensors (spread over runs) | per sensor | dropped | tracker fps | '
             'latency median / p95 (ms) | manager CPU % of a core | paper detector / tracker fps |',
             '|---|---:|---|---:|---:|---:|---:|---:|']
    for label, r in results.items():
        paper = '{} / {}'.format(*PAPER_TABLE5[label]) if label in PAPER_TABLE5 else '-'
        if r.error:
            lines.append(f'| {label} | {r.error} | | | | | | {paper} |')
            continue
        per_sensor = ', '.join(f'{c} {r.fps(n):.1f}' for c, n in r.per_sensor.items())
        dropped = 100.0 * (1.0 - r.detector_frames / r.input_frames) if r.input_frames else float('nan')
        lines.append(f'| {r.label} | {r.fps_text()} | {per_sensor} | {_number(dropped)} % | '
                     f'{r.fps(r.tracker_frames):.1f} | {_number(r.latency(50), 0)} / {_number(r.latency(95), 0)} | '
                     f'{_number(r.manager_cpu_percent(), 0)} | {paper} |')
    return '\n'.join(lines)


# --- plots ---------------------------------------------------------------------------------------------

def write_plots(out_dir, table2, traffic, table5):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    written = []

    def save(fig, name):
        fig.tight_layout()
        written.append(out_dir / name)
        fig.savefig(written[-1], dpi=110)
        plt.close(fig)

    if table2:
        fig, (rates, latencies) = plt.subplots(1, 2, figsize=(10, 4))
        x = np.arange(len(RESOLUTIONS))
        for offset, mode in ((-0.2, 'nodes'), (0.2, 'nodelets')):
            got = [table2.get((mode, r)) for r in RESOLUTIONS]
            rates.bar(x + offset, [g.fps(g.detector_frames) if g and not g.error else 0 for g in got], 0.4,
                      label=f'{mode} (measured)')
            rates.scatter(x + offset, [PAPER_TABLE2[(mode, r)] for r in RESOLUTIONS], marker='_', s=400,
                          color='black', zorder=3)
            latencies.bar(x + offset, [g.latency(50) if g and not g.error else 0 for g in got], 0.4, label=mode)
        rates.axhline(INPUT_RATE, color='grey', linestyle=':', label='input 30 Hz')
        rates.set_xticks(x, [r.upper() for r in RESOLUTIONS])
        rates.set_ylabel('detector frames per second')
        rates.set_title('Table 2 (black: paper)')
        rates.set_ylim(0, 38)
        rates.legend(fontsize=8, loc='upper center', ncol=3)
        latencies.set_xticks(x, [r.upper() for r in RESOLUTIONS])
        latencies.set_ylabel('median latency, sensor stamp to track (ms)')
        latencies.legend(fontsize=8)
        save(fig, 'table2_detector_rate.png')
    measured = {r: t for r, t in traffic.items() if isinstance(t, dict)}
    if measured:
        topics = sorted({topic for t in measured.values() for topic in t} & set(GRAPH_TOPICS), key=_traffic_row_order)
        fig, axis = plt.subplots(figsize=(9, 0.35 * len(topics) + 1.5))
        y = np.arange(len(topics))
        for index, resolution in enumerate(RESOLUTIONS):
            values = [measured.get(resolution, {}).get(t) for t in topics]
            axis.barh(y + (index - 1) * 0.27, [v.bandwidth / 1e6 if v and v.bandwidth > 0 else np.nan for v in values],
                      0.27, label=resolution.upper())
        axis.set_yticks(y, topics, fontsize=8)
        axis.set_xscale('log')
        axis.set_xlabel('MB/s')
        axis.axvline(0.1, color='red', linestyle=':', label='0.1 MB/s target for /detector/output')
        axis.invert_yaxis()
        axis.legend(fontsize=8)
        axis.set_title('Table 1: bandwidth per topic')
        save(fig, 'table1_bandwidth.png')
    usable = {k: v for k, v in table5.items() if not v.error}
    if usable:
        fig, axis = plt.subplots(figsize=(8, 4))
        x = np.arange(len(usable))
        axis.bar(x - 0.2, [v.fps(v.detector_frames) for v in usable.values()], 0.4, label='detector')
        axis.bar(x + 0.2, [v.fps(v.tracker_frames) for v in usable.values()], 0.4, label='tracker')
        with_paper = [i for i, k in enumerate(usable) if k in PAPER_TABLE5]
        axis.scatter(np.concatenate([x[with_paper] - 0.2, x[with_paper] + 0.2]),
                     [PAPER_TABLE5[k][0] for k in usable if k in PAPER_TABLE5] +
                     [PAPER_TABLE5[k][1] for k in usable if k in PAPER_TABLE5],
                     marker='_', s=400, color='black', zorder=3, label='paper')
        axis.set_xticks(x, list(usable), fontsize=8)
        axis.set_ylabel('frames per second')
        axis.set_title('Table 5: streams and hosts')
        axis.legend(fontsize=8)
        save(fig, 'table5_streams.png')
    return written


# --- command line --------------------------------------------------------------------------------------

def default_out_dir():
    base = Path(os.environ.get('RGBD_PT_ARTIFACTS') or REPO / 'artifacts')
    return base / 'architecture_benchmark'


def machine_line():
    load = os.getloadavg()
    return (f'{os.cpu_count()} cores, load average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} (1 / 5 / 15 min); '
            'the machine is shared, so other work shows in these numbers')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', type=Path, default=None, help='output folder (default: %(default)s)')
    parser.add_argument('--tables', default='2,1,5', help='which tables, comma separated (default 2,1,5)')
    parser.add_argument('--frames', type=int, default=90, help='frames per sensor played per run (default 90)')
    parser.add_argument('--repeats', type=int, default=3, help='runs per configuration of Tables 2 and 5 (default 3)')
    parser.add_argument('--soak-minutes', type=float, default=0.0,
                        help='also loop five people at VGA for this long and report the manager\'s memory growth')
    args = parser.parse_args(argv)
    tables = {t.strip() for t in args.tables.split(',') if t.strip()}
    if not tables <= {'1', '2', '5'}:
        parser.error(f'--tables takes 1, 2 and 5, got {args.tables!r}')
    if args.frames < 10:
        parser.error('--frames must be at least 10')
    if args.repeats < 1:
        parser.error('--repeats must be at least 1')
    if args.soak_minutes and args.soak_minutes < 2:
        parser.error('--soak-minutes must be at least 2 (the first minute is warm-up)')
    out_dir = args.out or default_out_dir()
    out_dir.mkdir(parents=True, exist_ok=True)

    def log(message):
        print(f'[benchmark_architecture] {message}', file=sys.stderr, flush=True)

    started = time.monotonic()
    report = [f'# Architecture benchmark\n\nMachine: {machine_line()} (at the start).\n']
    table2, zero_copy, traffic, table5 = {}, {}, {}, {}
    if '2' in tables:
        table2, zero_copy = measure_table2(out_dir, args.frames, args.repeats, log)
        report += ['## Table 2: detector rate, nodes vs nodelets (depth_image_proc + voxel filter + detector + '
                   'tracker, bag at 30 Hz)\n', table2_markdown(table2), '',
                   '### Zero copy inside the manager (message addresses logged on both sides of a hop)\n',
                   zero_copy_markdown(zero_copy), '']
    if '1' in tables:
        traffic = measure_table1(out_dir, args.frames, log)
        report += ['## Table 1: bandwidth of every topic (five people, 30 Hz; measured rate x mean size)\n',
                   table1_markdown(traffic), '']
    if '5' in tables:
        table5 = measure_table5(out_dir, args.frames, args.repeats, log)
        report += ['## Table 5: one stream vs three streams on one host vs three hosts (three_sensors)\n',
                   table5_markdown(table5), '']
    soak = {}
    if args.soak_minutes:
        soak = measure_soak(out_dir, args.soak_minutes, log)
        report += ['## Soak: memory of the manager over a looped run\n', soak_markdown(soak), '']
    plots = write_plots(out_dir, table2, traffic, table5)
    report.append(f'Machine at the end: {machine_line()}. Benchmark wall time {time.monotonic() - started:.0f} s.')
    report.append('Plots: ' + ', '.join(p.name for p in plots))
    text = '\n'.join(report) + '\n'
    print(text)
    (out_dir / 'architecture_benchmark.md').write_text(text)
    metrics = {'table2': {f'{m} {r}': vars(v) for (m, r), v in table2.items()},
               'zero_copy': {f'{m} {r}': h for (m, r), h in zero_copy.items()},
               'table1': {r: ({k: vars(v) for k, v in t.items()} if isinstance(t, dict) else t)
                          for r, t in traffic.items()},
               'table5': {k: vars(v) for k, v in table5.items()}, 'soak': soak}
    (out_dir / 'metrics.json').write_text(json.dumps(metrics, indent=1, default=str))
    log(f'wrote {out_dir / "architecture_benchmark.md"}, metrics.json and {len(plots)} plots')
    failed = [r for r in list(table2.values()) + list(table5.values()) if r.error and not r.error.startswith(
        'RuntimeError: skipped')]
    return 1 if failed or any(not isinstance(t, dict) for t in traffic.values()) else 0


if __name__ == '__main__':
    sys.exit(main())
