"""An articulated person of ellipsoids and capsules with a walking gait.

The body is built in the person's own frame (origin on the floor between the feet, x forward, y
left, z up) from anthropometric proportions of the height (Drillis & Contini): head, neck,
shoulder bar, chest, belly, hips, upper and lower arms, hands, thighs, shanks and feet. The gait
swings legs and arms with the phase 2*pi*walked/stride; knees flex in the swing phase; the body is
lowered so that the lower ankle stays at ankle height, which gives the vertical bob of walking.
`gait_amplitude` 0 is standing still with arms down.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from .geometry import rot_x, rot_y, rot_z
from .primitives import Capsule, Ellipsoid

STRIDE_PER_HEIGHT = 0.78    # one gait cycle (two steps) covers this many body heights


@dataclass
class Appearance:
    """Colours are BGR floats 0..255 (the image is bgr8)."""
    shirt: tuple
    trousers: tuple
    skin: tuple = (120.0, 150.0, 200.0)
    hair: tuple = (30.0, 40.0, 60.0)
    shoes: tuple = (40.0, 40.0, 40.0)
    long_sleeves: bool = True


@dataclass
class BodyShape:
    height: float = 1.75        # metres, floor to the top of the head
    build: float = 1.0          # width/depth scale of the trunk and limbs
    phase_offset: float = 0.0   # radians, so that people do not walk in step
    appearance: Appearance = field(default_factory=lambda: Appearance((150, 60, 40), (60, 50, 40)))


def _leg(hip, hip_flex, knee_flex, thigh_len, shank_len):
    thigh_dir = np.array([math.sin(hip_flex), 0.0, -math.cos(hip_flex)])
    knee = hip + thigh_len * thigh_dir
    shank_angle = hip_flex - knee_flex
    ankle = knee + shank_len * np.array([math.sin(shank_angle), 0.0, -math.cos(shank_angle)])
    return knee, ankle, shank_angle


def body_primitives(shape, walked, gait_amplitude, x, y, heading):
    """The person's primitives in the fixed frame, standing at floor point (x, y) facing `heading`."""
    H, b = shape.height, shape.build
    s = H / 1.75
    look = shape.appearance
    sleeve = look.shirt if look.long_sleeves else look.skin
    phase = 2.0 * math.pi * walked / (STRIDE_PER_HEIGHT * H) + shape.phase_offset
    amp = gait_amplitude

    hip_z = 0.530 * H
    thigh_len, shank_len = 0.245 * H, 0.246 * H
    ankle_height = 0.039 * H
    shoulder_z = 0.815 * H
    shoulder_y = 0.175 * b * s
    upper_arm_len, forearm_len = 0.186 * H, 0.146 * H

    legs = []
    for side, leg_phase in ((1.0, phase), (-1.0, phase + math.pi)):
        hip_flex = amp * 0.32 * math.sin(leg_phase)
        knee_flex = amp * (0.08 + 0.85 * max(0.0, math.cos(leg_phase + 0.35)) ** 2) + 0.03
        hip = np.array([0.0, side * 0.085 * b * s, hip_z])
        knee, ankle, shank_angle = _leg(hip, hip_flex, knee_flex, thigh_len, shank_len)
        legs.append((hip, knee, ankle, shank_angle))
    # lower the whole body so that the lower ankle is at ankle height
    drop = min(leg[2][2] for leg in legs) - ankle_height
    lift = np.array([0.0, 0.0, -drop])

    parts = []
    head_scale = s ** 0.5
    head_center = np.array([0.012 * s, 0.0, H - 0.115 * head_scale]) + lift
    hair_axis = np.array([-0.55, 0.0, 0.83])
    parts.append(Ellipsoid(head_center, np.eye(3), np.array([0.098, 0.079, 0.115]) * head_scale,
                           look.skin, tone_color=look.hair, tone_axis=hair_axis / np.linalg.norm(hair_axis),
                           tone_threshold=0.05))
    parts.append(Capsule(np.array([0.0, 0.0, 0.835 * H]) + lift, np.array([0.005, 0.0, 0.885 * H]) + lift,
                         0.052 * head_scale, look.skin))
    parts.append(Capsule(np.array([0.0, -0.15 * b * s, 0.800 * H]) + lift,
                         np.array([0.0, 0.15 * b * s, 0.800 * H]) + lift, 0.058 * b * s, look.shirt))
    lean = rot_y(0.03 * amp)
    parts.append(Ellipsoid(np.array([0.0, 0.0, 0.725 * H]) + lift, lean,
                           np.array([0.115 * b * s, 0.180 * b * s, 0.105 * H]), look.shirt))     # chest
    parts.append(Ellipsoid(np.array([0.0, 0.0, 0.625 * H]) + lift, lean,
                           np.array([0.105 * b * s, 0.158 * b * s, 0.085 * H]), look.shirt))     # belly
    parts.append(Ellipsoid(np.array([0.0, 0.0, 0.545 * H]) + lift, np.eye(3),
                           np.array([0.100 * b * s, 0.165 * b * s, 0.075 * H]), look.trousers))  # hips

    for (hip, knee, ankle, shank_angle), side in zip(legs, (1.0, -1.0)):
        hip, knee, ankle = hip + lift, knee + lift, ankle + lift
        parts.append(Capsule(hip, knee, 0.072 * b * s, look.trousers))
        parts.append(Capsule(knee, ankle, 0.052 * b * s, look.trousers))
        foot_pitch = 0.5 * shank_angle if ankle[2] > ankle_height + 0.01 else 0.0
        foot_rot = rot_y(-foot_pitch)
        foot_center = ankle + foot_rot @ np.array([0.055 * s, 0.0, -0.028 * s])
        parts.append(Ellipsoid(foot_center, foot_rot, np.array([0.125 * s, 0.047 * s, 0.040 * s]), look.shoes))

    for side, arm_phase in ((1.0, phase + math.pi), (-1.0, phase)):
        shoulder_flex = amp * 0.38 * math.sin(arm_phase)
        elbow_flex = 0.12 + amp * (0.25 + 0.2 * max(0.0, math.sin(arm_phase)))
        abduction = 0.10
        shoulder = np.array([0.0, side * shoulder_y, shoulder_z]) + lift
        swing = rot_x(side * -abduction) @ np.array([math.sin(shoulder_flex), 0.0, -math.cos(shoulder_flex)])
        elbow = shoulder + upper_arm_len * swing
        fore_angle = shoulder_flex + elbow_flex
        fore = rot_x(side * -abduction * 0.6) @ np.array([math.sin(fore_angle), 0.0, -math.cos(fore_angle)])
        wrist = elbow + forearm_len * fore
        parts.append(Capsule(shoulder, elbow, 0.047 * b * s, look.shirt))
        parts.append(Capsule(elbow, wrist, 0.039 * b * s, sleeve))
        parts.append(Ellipsoid(wrist + 0.055 * s * fore, rot_z(0.0), np.array([0.035, 0.028, 0.055]) * s, look.skin))

    rotation = rot_z(heading)
    translation = np.array([x, y, 0.0])
    return [part.transformed(rotation, translation) for part in parts]
