"""Waiting, in a rostest node, until the graph under test is connected (processes start slowly on a
loaded machine, and a bag played too early is simply lost)."""
import time

import rosgraph


def wait_for_graph(subscribed=(), published=(), subscribed_by=(), timeout=90.0, caller='/graph_ready'):
    """Blocks until every topic in `subscribed` has a subscriber, every one in `published` a
    publisher, and every (topic, node) in `subscribed_by` that node among its subscribers; raises
    AssertionError naming what is missing after `timeout` seconds."""
    master = rosgraph.Master(caller)
    deadline = time.time() + timeout
    while True:
        publishers, subscribers, _ = master.getSystemState()
        have_pub = {topic for topic, nodes in publishers if nodes}
        have_sub = {topic for topic, nodes in subscribers if nodes}
        sub_nodes = {topic: set(nodes) for topic, nodes in subscribers}
        missing = [f'a subscriber on {t}' for t in subscribed if t not in have_sub] + \
                  [f'a publisher on {t}' for t in published if t not in have_pub] + \
                  [f'{n} subscribed to {t}' for t, n in subscribed_by if n not in sub_nodes.get(t, ())]
        if not missing:
            return
        if time.time() > deadline:
            raise AssertionError(f'the graph did not come up in {timeout:.0f} s: no {", no ".join(missing)}')
        time.sleep(0.2)


def rendered_sensor_with_tf(scenario='ci_short'):
    """A renderer of a built-in scenario and its first sensor, with odom -> base_link (identity) and
    the sensors' static transforms broadcast, for rostests that publish rendered frames themselves.
    Returns (renderer, sensor, broadcaster); keep the broadcaster alive while the test runs."""
    import numpy as np
    import rospy
    import tf2_ros
    from rgbd_people_tracking_tooling.harness import frame_messages
    from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer
    from rgbd_people_tracking_tooling.harness.scenario import load_scenario

    renderer = ScenarioRenderer(load_scenario(scenario))
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    now = rospy.Time.now()
    identity = frame_messages.transform(now, 'odom', 'base_link', np.eye(4))
    broadcaster.sendTransform([identity] + frame_messages.static_transforms(renderer.scene.sensors, now))
    return renderer, renderer.scene.sensors[0], broadcaster
