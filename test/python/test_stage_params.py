"""The parameter table of each stage (src/ros/parameters.cpp, printed by `print_params`) against
everything else that names a parameter: cfg/*.cfg (dynamic_reconfigure clamps every field to its
cfg range whenever any field changes, so a range narrower than the table's silently changes a
value set at start-up), config/*.yaml (the documented defaults), docs/parameters.md and the
pcl/VoxelGrid settings of detection_module.launch."""
import json
import math
import re
import subprocess
import sys
import types
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
STAGES = {'voxel_filter': 'VoxelFilter', 'people_detector': 'PeopleDetector', 'tracker': 'Tracker'}


def print_params(*args):
    try:
        result = subprocess.run(['rosrun', 'rgbd_people_tracking', 'print_params', *args], capture_output=True,
                                text=True, timeout=30)
    except FileNotFoundError:
        pytest.skip('rosrun not on PATH: source the catkin workspace (devel/setup.bash) first')
    if result.returncode != 0:
        pytest.skip(f'print_params did not run (build and source the workspace): {result.stderr.strip()[:200]}')
    return result.stdout


@pytest.fixture(scope='module')
def tables():
    return json.loads(print_params('--json'))


def cfg_entries(stage):
    """The gen.add() calls of cfg/<Stage>.cfg, run with a stand-in for dynamic_reconfigure."""
    added = []

    class Generator:
        def add(self, name, paramtype, level, description, default=None, min=None, max=None, edit_method=''):
            added.append({'name': name, 'default': default, 'min': min, 'max': max})

        def generate(self, *args):
            return 0

    module = types.ModuleType('dynamic_reconfigure.parameter_generator_catkin')
    module.ParameterGenerator = Generator
    for type_name in ('double_t', 'int_t', 'bool_t', 'str_t'):
        setattr(module, type_name, type_name)
    saved = {name: sys.modules.get(name) for name in ('dynamic_reconfigure', module.__name__)}
    sys.modules['dynamic_reconfigure'] = types.ModuleType('dynamic_reconfigure')
    sys.modules[module.__name__] = module
    try:
        code = (REPO / 'cfg' / f'{STAGES[stage]}.cfg').read_text()
        with pytest.raises(SystemExit):
            exec(compile(code, f'{STAGES[stage]}.cfg', 'exec'), {'__name__': '__main__'})
    finally:
        for name, old in saved.items():
            if old is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = old
    return added


def same(a, b):
    if isinstance(a, (int, float)) and not isinstance(a, bool) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-9)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


@pytest.mark.parametrize('stage', STAGES)
def test_cfg_serves_the_live_parameters_with_the_table_defaults_and_ranges(tables, stage):
    live = {p['name']: p for p in tables[stage] if p['live']}
    served = {p['name']: p for p in cfg_entries(stage)}
    assert sorted(served) == sorted(live), \
        f'cfg/{STAGES[stage]}.cfg and the {stage} table list different live parameters'
    for name, entry in served.items():
        for field in ('default', 'min', 'max'):
            assert same(entry[field], live[name][field]), \
                f'cfg/{STAGES[stage]}.cfg: {name} {field} is {entry[field]}, the table says {live[name][field]}'


@pytest.mark.parametrize('stage', STAGES)
def test_yaml_lists_every_parameter_with_the_table_default(tables, stage):
    path = REPO / 'config' / f'{stage}.yaml'
    documented = yaml.safe_load(path.read_text())
    text = path.read_text()
    table = {p['name']: p for p in tables[stage]}
    limits = {p['name']: p for p in tables['input_limits']}
    unknown = sorted(set(documented) - set(table) - set(limits))
    assert not unknown, f'{path.name}: {unknown} are in no parameter table (a typo, or a parameter nothing reads)'
    for name, entry in table.items():
        if entry['optional']:
            assert name not in documented or same(documented[name], entry['default'])
            assert re.search(rf'^#\s*{name}:', text, re.M) or name in documented, \
                f'{path.name} does not mention the optional parameter {name} (as a comment "# {name}: ...")'
            continue
        assert name in documented, f'{path.name} lacks {name} (default {entry["default"]})'
    for name, value in documented.items():
        entry = table.get(name) or limits[name]
        assert same(value, entry['default']), \
            f'{path.name}: {name} is {value!r}, the table default {entry["default"]!r}'


@pytest.mark.parametrize('stage', STAGES)
def test_yaml_marks_exactly_the_live_parameters(tables, stage):
    path = REPO / 'config' / f'{stage}.yaml'
    live = {p['name'] for p in tables[stage] if p['live']}
    marked = set()
    for line in path.read_text().splitlines():
        match = re.match(r'^#?\s*(\w+):[^#]*#\s*\(live\)', line)
        if match:
            marked.add(match.group(1))
    assert marked == live, f'{path.name}: "(live)" on {sorted(marked)}, the table has {sorted(live)} live'


def test_every_default_is_inside_its_range(tables):
    for stage, params in tables.items():
        for p in params:
            if 'min' not in p or (p['optional'] and p['default'] == []):
                continue
            values = p['default'] if isinstance(p['default'], list) else [p['default']]
            for value in values:
                assert p['min'] <= value <= p['max'], \
                    f'{stage}.{p["name"]}: default {value} outside [{p["min"]}, {p["max"]}]'


def test_docs_are_printed_from_the_tables():
    docs = REPO / 'docs' / 'parameters.md'
    assert docs.read_text() == print_params('--markdown'), \
        'docs/parameters.md is stale: rosrun rgbd_people_tracking print_params --markdown > docs/parameters.md'


def test_pcl_voxel_grid_settings_of_the_launch_file_are_the_voxel_filter_defaults(tables):
    defaults = {p['name']: p['default'] for p in tables['voxel_filter']}
    launch = ET.parse(REPO / 'launch' / 'detection_module.launch')
    node = next(n for n in launch.iter('node') if n.get('name') == 'voxel_grid')
    params = {p.get('name'): p.get('value') for p in node.iter('param')}
    assert same(float(params['leaf_size']), defaults['voxel_size'])
    assert same(float(params['filter_limit_min']), defaults['min_depth'])
    assert same(float(params['filter_limit_max']), defaults['max_depth'])
