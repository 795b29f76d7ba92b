"""Geometric facts about a scenario's motion, without rendering: how close people come to each other
and to obstacles, who stands still, and whether anyone leaves the room or walks through something.

Gaps are between footprints on the floor: a person is a disc of their body's half-width (shoulders
and arms, 0.222 m for a 1.75 m person of build 1), an obstacle its footprint (rectangle or disc).
"""
import math
from dataclasses import dataclass

import numpy as np

from .scene import Scene

BODY_HALF_WIDTH = 0.222     # metres, for height 1.75 and build 1 (body.py proportions)


def person_half_width(spec):
    return BODY_HALF_WIDTH * spec.build * spec.height / 1.75


def _obstacle_footprint(spec):
    """('rect', centre, yaw, half_x, half_y) or ('disc', centre, radius)."""
    centre = np.array([spec.x, spec.y])
    if spec.type in ('box', 'cabinet', 'table'):
        return ('rect', centre, spec.yaw, spec.size[0] / 2, spec.size[1] / 2)
    if spec.type == 'whiteboard':
        width = (spec.size or (1.8, 1.2))[0]
        return ('rect', centre, spec.yaw, 0.25, width / 2 + 0.04)
    if spec.type == 'pole':
        return ('disc', centre, spec.radius)
    if spec.type == 'coat_rack':
        return ('disc', centre, 0.38)
    if spec.type == 'chair':
        return ('disc', centre, 0.33)
    raise ValueError(spec.type)


def footprint_distance(footprint, point):
    """Distance from a floor point to an obstacle footprint (0 inside)."""
    if footprint[0] == 'disc':
        return max(0.0, float(np.linalg.norm(point - footprint[1])) - footprint[2])
    _, centre, yaw, half_x, half_y = footprint
    c, s = math.cos(yaw), math.sin(yaw)
    d = point - centre
    local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    outside = np.maximum(np.abs(local) - np.array([half_x, half_y]), 0.0)
    return float(np.linalg.norm(outside))


@dataclass
class ScenarioFacts:
    min_person_gap: float           # metres between the closest two people (inf with fewer than two)
    closest_people: tuple
    min_obstacle_gap: float         # metres between a person and the closest obstacle
    closest_obstacle: tuple         # (person id, obstacle index)
    standing_people: list           # ids of people who stand still for at least a second
    outside_room: list              # (what, time) of people or the robot closer than 0.2 m to a wall
    collisions: list                # (person id, other, time) with a negative gap


def scenario_facts(scenario, step=0.05):
    scene = Scene(scenario)
    times = np.arange(0.0, scenario.duration, step)
    specs = {spec.id: spec for spec in scenario.people}
    radius = {pid: person_half_width(spec) for pid, spec in specs.items()}
    footprints = [_obstacle_footprint(spec) for spec in scenario.obstacles]
    facts = ScenarioFacts(math.inf, (), math.inf, (), [], [], [])
    standing_time = {pid: 0.0 for pid in specs}
    (x0, x1), (y0, y1) = scenario.room.x, scenario.room.y

    def inside(x, y, margin=0.2):
        return x0 + margin <= x <= x1 - margin and y0 + margin <= y <= y1 - margin

    for t in times:
        present = []
        for person in scene.people:
            state = person.path.state(t)
            if not state.exists:
                continue
            present.append((person.id, np.array([state.x, state.y])))
            if state.speed == 0.0:
                standing_time[person.id] += step
            if not inside(state.x, state.y):
                facts.outside_room.append((person.id, round(float(t), 2)))
            for k, footprint in enumerate(footprints):
                gap = footprint_distance(footprint, np.array([state.x, state.y])) - radius[person.id]
                if gap < facts.min_obstacle_gap:
                    facts.min_obstacle_gap, facts.closest_obstacle = gap, (person.id, k)
                if gap < 0:
                    facts.collisions.append((person.id, f'obstacle {k}', round(float(t), 2)))
        for i in range(len(present)):
            for j in range(i + 1, len(present)):
                (a, pa), (b, pb) = present[i], present[j]
                gap = float(np.linalg.norm(pa - pb)) - radius[a] - radius[b]
                if gap < facts.min_person_gap:
                    facts.min_person_gap, facts.closest_people = gap, (a, b)
                if gap < 0:
                    facts.collisions.append((a, f'person {b}', round(float(t), 2)))
        x, y, _ = scene.robot_pose(t)
        if not inside(x, y):
            facts.outside_room.append(('robot', round(float(t), 2)))
    facts.standing_people = sorted(pid for pid, seconds in standing_time.items() if seconds >= 1.0)
    return facts
