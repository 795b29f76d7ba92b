"""Rendered scenarios, kept on disk and reused while the scenario and the renderer are unchanged.

    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    paths = rendered_scenario('ci_short')      # renders once, then returns the cached files
    paths.bag, paths.ground_truth, paths.frames

The cache lives in $RGBD_PT_SCENARIO_CACHE, else $RGBD_PT_ARTIFACTS/scenarios, else
~/.cache/rgbd_people_tracking/scenarios. A scenario is rendered again when its yaml, the requested
options or any source file of the renderer change (a hash of them is stored beside the bag).
"""
import hashlib
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

from .scenario import load_scenario

_RENDERER_MODULES = ('body.py', 'bag_writer.py', 'geometry.py', 'kinect.py', 'primitives.py', 'render.py',
                     'renderer.py', 'scenario.py', 'scene.py', 'trajectory.py')


@dataclass(frozen=True)
class RenderedScenario:
    name: str
    bag: Path
    ground_truth: Path
    frames: Path
    rendered: bool = False  # rendered by the call that returned it (False: found in the cache)


def cache_dir():
    for variable, suffix in (('RGBD_PT_SCENARIO_CACHE', ''), ('RGBD_PT_ARTIFACTS', 'scenarios')):
        if os.environ.get(variable):
            return Path(os.environ[variable]) / suffix
    return Path.home() / '.cache' / 'rgbd_people_tracking' / 'scenarios'


def _fingerprint(scenario_source, options):
    digest = hashlib.sha256(repr(sorted(options.items())).encode())
    digest.update(Path(scenario_source).read_bytes() if Path(scenario_source).is_file() else
                  str(scenario_source).encode())
    here = Path(__file__).parent
    for module in _RENDERER_MODULES:
        if (here / module).is_file():
            digest.update((here / module).read_bytes())
    return digest.hexdigest()


def _cache_entry(name_or_path, frames, resolution, directory):
    """(scenario, its RenderedScenario, its fingerprint, whether an up-to-date copy is cached)."""
    scenario = load_scenario(name_or_path)
    if frames is not None:
        scenario = replace(scenario, frames=min(frames, scenario.frames))
    if resolution is not None:
        scenario = replace(scenario, depth_resolution=resolution)
    suffix = ''.join(f'_{k}{v}' for k, v in (('f', frames), ('', resolution)) if v is not None)
    out = Path(directory or cache_dir()) / f'{scenario.name}{suffix}'
    result = RenderedScenario(scenario.name, out / f'{scenario.name}.bag', out / f'{scenario.name}.gt.txt',
                              out / f'{scenario.name}.frames.txt')
    source = scenario.source if getattr(scenario, 'source', None) else name_or_path
    fingerprint = _fingerprint(source, {'frames': frames, 'resolution': resolution, 'name': scenario.name})
    stamp = out / 'fingerprint.txt'
    cached = stamp.is_file() and stamp.read_text().strip() == fingerprint and all(
        p.is_file() for p in (result.bag, result.ground_truth, result.frames))
    return scenario, result, fingerprint, cached


def rendered_scenario(name_or_path, frames=None, resolution=None, directory=None, progress=None):
    """Render `name_or_path` (a built-in name or a yaml) unless an up-to-date copy is cached."""
    from .render import render_scenario  # rendering pulls in the renderer only when needed
    scenario, result, fingerprint, cached = _cache_entry(name_or_path, frames, resolution, directory)
    if cached:
        return result
    out = result.bag.parent
    # Render beside the cache entry and swap it in, so an interrupted render never looks complete.
    # A fresh directory (mkdtemp: O_EXCL), never a name someone may have planted a link at.
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=out.parent, prefix=f'{out.name}.rendering-'))
    try:
        render_scenario(scenario, staging, progress=sys.stderr.isatty() if progress is None else progress)
        (staging / 'fingerprint.txt').write_text(fingerprint + '\n')
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    shutil.rmtree(out, ignore_errors=True)
    staging.rename(out)
    return replace(result, rendered=True)
