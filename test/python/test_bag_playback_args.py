"""tracking.launch's bag playback arguments: with bag_required:=false the graph stays up after a
short bag ends (rviz and ground:=click need it), with the default the whole launch ends with the bag;
loop:=true keeps playing it."""
import os
import time

import pytest

from ros_graph_support import require_ros_graph

MANAGER = '/rgbd_people_tracking_manager'
STAYS_UP_FOR = 3.0   # s after the bag's end that the graph must still run with bag_required:=false


def player_pid(ros):
    try:
        return ros.node_pid('/player')
    except (LookupError, OSError):
        return None


def process_alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False


def bag_duration(path):
    import rosbag
    with rosbag.Bag(str(path)) as bag:
        return bag.get_end_time() - bag.get_start_time()


def start_graph(ros, scenario, **args):
    from rgbd_people_tracking_tooling.architecture.processes import wait_until
    graph = ros.launch('graph', 'tracking.launch', {'bag': str(scenario.bag), 'bag_delay': '1.0', 'output': 'screen',
                                                    **args})
    pid = wait_until(lambda: player_pid(ros) or not graph.running(), 90.0, what='rosbag play registered')
    assert graph.running(), f'roslaunch exited before the bag played; log {graph.log_path}:\n{graph.log_tail()}'
    return graph, pid


@pytest.mark.parametrize('bag_required', ['false', 'true'])
def test_bag_required_decides_whether_the_graph_outlives_the_bag(tmp_path, bag_required):
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.processes import wait_until
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    scenario = rendered_scenario('ci_short')
    with RosSession(tmp_path) as ros:
        graph, pid = start_graph(ros, scenario, bag_required=bag_required)
        wait_until(lambda: not process_alive(pid), 60.0, what='the end of the bag')
        if bag_required == 'true':
            wait_until(lambda: not graph.running(), 20.0, what='roslaunch ending with the required bag')
            return
        time.sleep(STAYS_UP_FOR)
        assert graph.running(), f'roslaunch exited with the bag; log {graph.log_path}:\n{graph.log_tail()}'
        assert ros.node_pid(MANAGER) > 0, 'the nodelet manager is gone'


def test_loop_plays_the_bag_again(tmp_path):
    require_ros_graph()
    from rgbd_people_tracking_tooling.architecture.ros_session import RosSession
    from rgbd_people_tracking_tooling.harness.scenario_cache import rendered_scenario
    scenario = rendered_scenario('ci_short')
    with RosSession(tmp_path) as ros:
        graph, pid = start_graph(ros, scenario, loop='true')
        time.sleep(1.0 + 2 * bag_duration(scenario.bag))  # the delay, then twice the bag
        assert process_alive(pid), 'rosbag play ended: --loop was not passed'
        assert graph.running()
