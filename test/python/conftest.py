"""pytest set-up for test/python.

The source trees go on sys.path after whatever the environment has (a sourced devel space comes
first), so the ROS-free unit tests also run from a bare checkout. Every test of the modules listed in
UNIT_TEST_MODULES gets the `unit` marker (pytest.ini): `pytest -m unit` runs them alone in seconds.
A module belongs there when it needs no ROS master, no built workspace and no rendered scenario.
"""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
for source_folder in (REPO / 'src', REPO / 'test' / 'tooling'):
    if str(source_folder) not in sys.path:
        sys.path.append(str(source_folder))

UNIT_TEST_MODULES = {
    'test_architecture_benchmark_logic.py',
    'test_clear_mot.py',
    'test_follower_closed_loop_record.py',
    'test_follower_control_law.py',
    'test_follower_diff_drive.py',
    'test_follower_input_limits.py',
    'test_follower_kinematic_loop.py',
    'test_follower_metrics.py',
    'test_follower_params.py',
    'test_follower_stop_conditions.py',
    'test_follower_target_selection.py',
    'test_mot_files.py',
    'test_process_usage.py',
    'test_scenario.py',
    'test_scenario_paths.py',
}


def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.name in UNIT_TEST_MODULES:
            item.add_marker(pytest.mark.unit)
