"""Renderer geometry, visibility, the Kinect noise model, determinism and what the depth shows."""
import math

import numpy as np
import pytest

from rgbd_people_tracking_tooling.harness import kinect
from rgbd_people_tracking_tooling.harness.geometry import kinect_rgb_camera, rot_x, rot_z
from rgbd_people_tracking_tooling.harness.primitives import Box, Capsule, Cylinder, Ellipsoid
from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer, _Buffers, _Grid, draw_primitive
from rgbd_people_tracking_tooling.harness.scenario import load_scenario, parse_scenario

GREY = (128.0, 128.0, 128.0)


def make_scenario(people, obstacles=(), **extra):
    data = {'seed': 5, 'frames': 10, 'room': {'x': [-2.0, 14.0], 'y': [-5.0, 5.0]},
            'robot': {'pose': [0.0, 0.0, 0.0]}, 'people': list(people), 'obstacles': list(obstacles)}
    data.update(extra)
    return parse_scenario(data, source='test')


def render_clean(scenario, t=0.0, **kwargs):
    return ScenarioRenderer(scenario, noise=False).render(t, **kwargs)


def box_iou(a, b):
    ax1, ay1, ax2, ay2 = a[0], a[1], a[0] + a[2], a[1] + a[3]
    bx1, by1, bx2, by2 = b[0], b[1], b[0] + b[2], b[1] + b[3]
    inter = max(0.0, min(ax2, bx2) - max(ax1, bx1)) * max(0.0, min(ay2, by2) - max(ay1, by1))
    return inter / (a[2] * a[3] + b[2] * b[3] - inter)


def label_box(labels, label, scale=1):
    vs, us = np.nonzero(labels == label)
    return (us.min() * scale, vs.min() * scale, (us.max() + 1 - us.min()) * scale, (vs.max() + 1 - vs.min()) * scale)


# --- primitives: silhouettes and surfaces -------------------------------------------------------

PRIMITIVES = {
    'sphere': Ellipsoid((0.4, -0.3, 4.0), np.eye(3), (0.2, 0.2, 0.2), GREY),
    'ellipsoid': Ellipsoid((-0.6, 0.2, 3.0), rot_z(0.5) @ rot_x(0.3), (0.1, 0.3, 0.2), GREY),
    'capsule': Capsule((-0.5, 0.2, 3.0), (0.3, -0.4, 3.5), 0.1, GREY),
    'box': Box((0.2, 0.3, 2.5), rot_z(0.4) @ rot_x(0.2), (0.3, 0.2, 0.1), GREY),
    'cylinder': Cylinder((0.0, 0.4, 3.0), (0.1, -0.5, 3.2), 0.12, GREY),
}


def _draw(primitive):
    camera = kinect_rgb_camera()
    buffers = _Buffers(camera.height, camera.width)
    draw_primitive(primitive, 7, buffers, _Grid(camera), np.array([0.0, 0.0, -1.0]))
    return camera, buffers


@pytest.mark.parametrize('name', ['sphere', 'ellipsoid', 'capsule', 'box'])
def test_silhouette_fills_the_projected_bounds(name):
    primitive = PRIMITIVES[name]
    camera, buffers = _draw(primitive)
    vs, us = np.nonzero(buffers.labels == 7)
    bounds = primitive.pixel_bounds(camera)
    assert abs(us.min() - bounds[0]) <= 1.0 and abs(us.max() - bounds[1]) <= 1.0
    assert abs(vs.min() - bounds[2]) <= 1.0 and abs(vs.max() - bounds[3]) <= 1.0


def _surface_residual(primitive, points):
    if isinstance(primitive, Ellipsoid):
        local = (points - primitive.center) @ primitive.rotation / primitive.semi_axes
        return np.abs(np.linalg.norm(local, axis=1) - 1.0) * primitive.semi_axes.min()
    if isinstance(primitive, Box):
        local = np.abs((points - primitive.center) @ primitive.rotation) - primitive.half_extents
        return np.abs(local.max(axis=1))
    axis = primitive.b - primitive.a
    s = np.clip((points - primitive.a) @ axis / (axis @ axis), 0.0, 1.0)
    radial = np.linalg.norm(points - primitive.a - s[:, None] * axis, axis=1)
    if isinstance(primitive, Capsule):
        return np.abs(radial - primitive.radius)
    on_side = np.abs(radial - primitive.radius)
    along = (points - primitive.a) @ axis / np.linalg.norm(axis)
    on_cap = np.minimum(np.abs(along), np.abs(along - np.linalg.norm(axis)))
    return np.minimum(on_side, on_cap)


@pytest.mark.parametrize('name', sorted(PRIMITIVES))
def test_depth_is_the_optical_z_of_a_surface_point(name):
    primitive = PRIMITIVES[name]
    camera, buffers = _draw(primitive)
    vs, us = np.nonzero(buffers.labels == 7)
    z = buffers.depth[vs, us].astype(float)
    points = np.stack([(us - camera.cx) / camera.fx * z, (vs - camera.cy) / camera.fy * z, z], axis=1)
    assert len(points) > 200
    assert np.percentile(_surface_residual(primitive, points), 99) < 2e-3


def test_sphere_on_the_optical_axis_projects_at_the_principal_point():
    camera, buffers = _draw(Ellipsoid((0.0, 0.0, 4.0), np.eye(3), (0.2, 0.2, 0.2), GREY))
    vs, us = np.nonzero(buffers.labels == 7)
    assert us.mean() == pytest.approx(camera.cx, abs=0.5) and vs.mean() == pytest.approx(camera.cy, abs=0.5)
    radius_px = 0.2 * camera.fx / math.sqrt(4.0 ** 2 - 0.2 ** 2)
    assert len(us) == pytest.approx(math.pi * radius_px ** 2, rel=0.03)
    assert buffers.depth[240, 320] == pytest.approx(3.8, abs=1e-3)


# --- people: box, visibility, occlusion ----------------------------------------------------------

def test_box_spans_the_body_from_head_to_feet():
    frame = render_clean(make_scenario([{'id': 1, 'height': 1.80, 'path': [[5.0, 0.8]], 'facing': 180}]))
    (person,) = frame.people
    assert person.visibility == pytest.approx(1.0)
    assert box_iou(person.box, label_box(frame.labels, 1)) > 0.97
    # top of the box = projected top of the head, bottom = the floor under the feet
    t_optical_odom = np.linalg.inv(frame.t_odom_optical)
    top, floor = ((t_optical_odom @ np.array([5.0, 0.8, z, 1.0]))[:3] for z in (person.height, 0.0))
    assert person.box[1] == pytest.approx(frame.rgb_camera.project(top)[0, 1] + 0.5, abs=3.0)
    assert person.box[1] + person.box[3] == pytest.approx(frame.rgb_camera.project(floor)[0, 1] + 0.5, abs=3.0)
    assert person.height == pytest.approx(1.80, abs=0.01)
    assert person.floor_point == (5.0, 0.8, 0.0)


def test_person_behind_a_cabinet_is_in_view_with_zero_visibility():
    frame = render_clean(make_scenario(
        [{'id': 1, 'path': [[7.0, 0.0]]}, {'id': 2, 'path': [[4.0, 2.0]]}],
        [{'type': 'cabinet', 'at': [5.0, 0.0], 'size': [0.5, 1.4, 1.95]}]))
    truth = {p.id: p for p in frame.people}
    assert truth[1].visibility == 0.0 and truth[1].box[2] > 10
    assert not (frame.labels == 1).any()
    assert truth[2].visibility == pytest.approx(1.0)


def test_person_behind_another_is_almost_hidden_and_the_boxes_overlap():
    frame = render_clean(make_scenario([
        {'id': 1, 'height': 1.85, 'build': 1.2, 'path': [[3.0, 0.0]], 'facing': 180},
        {'id': 2, 'height': 1.60, 'path': [[6.0, 0.0]], 'facing': 180}]))
    truth = {p.id: p for p in frame.people}
    assert truth[1].visibility == pytest.approx(1.0)
    assert truth[2].visibility < 0.05
    assert box_iou(truth[1].box, truth[2].box) > 0.1


@pytest.mark.parametrize('distance', [6.0, 2.6])    # far: every pixel counted; near: a pixel lattice
def test_visibility_is_the_seen_fraction_of_the_body(distance):
    person = {'id': 1, 'path': [[distance, 0.3]], 'facing': 150}
    box = {'type': 'box', 'at': [distance - 1.5, 0.2], 'size': [0.4, 1.0, 0.7]}
    alone = render_clean(make_scenario([person]))
    hidden = render_clean(make_scenario([person], [box]))
    expected = (hidden.labels == 1).sum() / (alone.labels == 1).sum()
    assert 0.3 < expected < 0.9
    assert hidden.people[0].visibility == pytest.approx(expected, abs=0.01)
    assert alone.people[0].visibility == pytest.approx(1.0)


def test_person_leaving_the_image_has_a_clipped_box_and_partial_visibility():
    frame = render_clean(make_scenario([{'id': 1, 'path': [[3.0, 1.85]], 'facing': 180}]))
    (person,) = frame.people
    assert person.box[0] == 0.0 and person.box[2] < 60
    assert 0.05 < person.visibility < 0.9
    assert render_clean(make_scenario([{'id': 1, 'path': [[3.0, 4.5]]}])).people == []


def test_people_beyond_the_ground_truth_range_are_dont_care():
    far = make_scenario([{'id': 1, 'path': [[12.5, 0.0]]}], gt_max_depth=9.0)
    frame = render_clean(far)
    (person,) = frame.people
    assert (frame.labels == 1).any() and person.visibility == 0.0 and person.box[3] > 20
    near = render_clean(make_scenario([{'id': 1, 'path': [[12.5, 0.0]]}], gt_max_depth=15.0))
    assert near.people[0].visibility == pytest.approx(1.0)


def test_walking_moves_the_legs_and_keeps_a_foot_on_the_floor():
    scenario = make_scenario([{'id': 1, 'speed': 1.2, 'path': [[3.0, 3.0], [3.0, -3.0]]}])
    renderer = ScenarioRenderer(scenario, noise=False)
    boxes = []
    for t in np.linspace(1.5, 3.5, 9):
        primitives, _ = renderer.scene.people[0].primitives(t)
        assert min(p.lowest_z() for p in primitives) == pytest.approx(0.0, abs=0.02)
        boxes.append(renderer.render(t).people[0].box[2])
    assert max(boxes) > 1.3 * min(boxes)    # the stride widens and narrows the side view


# --- moving robot, portrait sensor ---------------------------------------------------------------

def test_base_pose_moves_the_view():
    scenario = make_scenario([{'id': 1, 'path': [[6.0, 0.0]]}])
    renderer = ScenarioRenderer(scenario, noise=False)
    straight = renderer.render(0.0, base_pose=(0.0, 0.0, 0.0)).people[0]
    nearer = renderer.render(0.0, base_pose=(2.0, 0.0, 0.0)).people[0]
    turned = renderer.render(0.0, base_pose=(0.0, 0.0, math.radians(15))).people[0]
    assert nearer.box[3] > 1.4 * straight.box[3]

    def centre(person):
        return person.box[0] + person.box[2] / 2
    assert centre(turned) > centre(straight) + 100     # turning left moves the person right


def test_a_sensor_rolled_on_its_side_sees_people_sideways():
    person = {'id': 1, 'path': [[4.0, 0.0]]}
    rolled = render_clean(make_scenario([person], sensors=[{'name': 'camera', 'roll': 90.0, 'tilt': 0.0}]))
    (truth,) = rolled.people
    assert rolled.rgb.shape == (480, 640, 3)
    assert truth.box[2] > 2.5 * truth.box[3]
    # rolled +90 about the forward axis the sensor's left looks up: the head is on the image's left
    up_in_optical = np.linalg.inv(rolled.t_odom_optical)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    assert up_in_optical == pytest.approx([-1.0, 0.0, 0.0], abs=1e-9)
    head_top = (np.linalg.inv(rolled.t_odom_optical) @ np.array([4.0, 0.0, truth.height, 1.0]))[:3]
    assert rolled.rgb_camera.project(head_top)[0, 0] == pytest.approx(np.nonzero(rolled.labels == 1)[1].min(), abs=3.0)


def test_a_camera_outside_the_room_is_an_error():
    renderer = ScenarioRenderer(make_scenario([]), noise=False)
    with pytest.raises(ValueError, match='outside the room'):
        renderer.render(0.0, base_pose=(20.0, 0.0, 0.0))


def test_portrait_sensor_gives_upright_480x640_images():
    scenario = make_scenario([{'id': 1, 'path': [[4.0, 0.0]]}],
                             sensors=[{'name': 'cam1', 'orientation': 'portrait', 'tilt': 0.0}],
                             depth_resolution='qvga')
    frame = render_clean(scenario)
    assert frame.rgb.shape == (640, 480, 3) and frame.depth.shape == (320, 240)
    (person,) = frame.people
    assert person.box[3] > 2.5 * person.box[2]


# --- Kinect model --------------------------------------------------------------------------------

def wall_frame(distance, seed=3, yaw=0.0):
    """The sensor 1.5 m high, looking at the room's end wall `distance` metres away (turned by yaw)."""
    scenario = make_scenario([], room={'x': [-2.0, distance], 'y': [-8.0, 8.0], 'height': 6.0}, seed=seed,
                             sensors=[{'name': 'camera', 'mount': [0.0, 0.0, 1.5], 'tilt': 0.0, 'yaw': yaw}])
    return ScenarioRenderer(scenario).render(0.0)


def wall_depth(distance, seed=3):
    return wall_frame(distance, seed).depth


def test_depth_noise_grows_with_the_square_of_the_distance():
    # a wall seen at 25 degrees spans many disparity values, so the 1/8 pixel rounding averages out
    sigmas = {}
    for distance in (1.5, 3.0, 5.0):
        frame = wall_frame(distance * math.cos(math.radians(25)), yaw=25.0)
        measured, clean = frame.depth[140:340, 220:420], frame.clean_depth[140:340, 220:420]
        valid = np.isfinite(measured)
        assert 0.001 < 1.0 - valid.mean() < 0.006                  # 0.3 % random dropout
        error = (measured - clean)[valid]
        assert abs(error.mean()) < 0.2 * kinect.DEPTH_NOISE_COEFF * distance ** 2
        assert (error / clean[valid] ** 2).std() == pytest.approx(kinect.DEPTH_NOISE_COEFF, rel=0.1)
        sigmas[distance] = error.std()
    assert sigmas[5.0] / sigmas[1.5] == pytest.approx((5.0 / 1.5) ** 2, rel=0.15)


def test_depth_is_quantised_in_eighths_of_a_pixel_of_disparity():
    patch = wall_depth(4.0)[200:280, 280:360]
    disparity = kinect.FOCAL_VGA * kinect.BASELINE / patch[np.isfinite(patch)]
    assert np.allclose(disparity * 8, np.round(disparity * 8), atol=1e-3)


def test_out_of_range_depth_is_missing():
    assert np.isnan(wall_depth(9.8)[200:280, 280:360]).all()


def test_projector_shadow_falls_left_of_a_nearer_object():
    disparity = np.full((4, 100), 10.0, dtype=np.float32)
    disparity[:, 50:60] = 20.0                              # 2 m object in front of a 3.9 m wall
    shadow = kinect.projector_shadow(disparity)
    assert shadow[:, 41:50].all() and not shadow[:, :40].any() and not shadow[:, 50:].any()


def test_about_sixty_percent_of_depth_edge_pixels_are_lost():
    clean = np.full((480, 640), 4.0, dtype=np.float32)
    clean[:, 320:] = 2.0
    depth = kinect.kinect_depth(clean, np.random.default_rng(0))
    assert np.isnan(depth[:, 320]).mean() == pytest.approx(0.6, abs=0.08)     # near side of the edge
    assert np.isnan(depth[:, 100]).mean() < 0.02


# --- determinism, depth vs boxes -----------------------------------------------------------------

def test_same_seed_renders_identical_frames_and_another_seed_other_noise():
    scenario = load_scenario('ci_short')
    first = ScenarioRenderer(scenario).render(0.5)
    second = ScenarioRenderer(load_scenario('ci_short')).render(0.5)
    assert np.array_equal(first.rgb, second.rgb)
    assert np.array_equal(first.depth, second.depth, equal_nan=True)
    assert first.people == second.people
    other = ScenarioRenderer(parse_scenario({**_ci_short_data(), 'seed': 99}, 'other')).render(0.5)
    assert not np.array_equal(first.depth, other.depth, equal_nan=True)


def _ci_short_data():
    import yaml
    from rgbd_people_tracking_tooling.harness.scenario import scenario_dir
    return yaml.safe_load((scenario_dir() / 'ci_short.yaml').read_text())


def test_person_boxes_match_where_their_depth_points_project():
    renderer = ScenarioRenderer(load_scenario('ci_short'))       # QVGA depth
    frame = renderer.render(0.5)
    k = frame.labels.shape[0] // frame.depth.shape[0]
    labels = frame.labels[::k, ::k]
    checked = 0
    for person in frame.people:
        mine = (labels == person.id) & np.isfinite(frame.depth)
        if person.visibility < 0.95 or mine.sum() < 50:
            continue
        vs, us = np.nonzero(mine)
        points_box = (us.min() * k, vs.min() * k, (us.max() + 1 - us.min()) * k, (vs.max() + 1 - vs.min()) * k)
        assert box_iou(points_box, person.box) > 0.8
        # the points are where the ground truth says the person stands
        z = frame.depth[vs, us].astype(float)
        cam = frame.depth_camera
        points = np.stack([(us - cam.cx) / cam.fx * z, (vs - cam.cy) / cam.fy * z, z, np.ones_like(z)], axis=1)
        odom = points @ frame.t_odom_optical.T
        assert np.median(odom[:, 0]) == pytest.approx(person.floor_point[0], abs=0.25)
        assert np.median(odom[:, 1]) == pytest.approx(person.floor_point[1], abs=0.25)
        assert np.percentile(odom[:, 2], 99.5) == pytest.approx(person.height, abs=0.12)
        checked += 1
    assert checked >= 2


def test_a_shiny_floor_returns_no_depth_and_looks_the_same():
    from dataclasses import replace
    shiny = load_scenario('shiny_floor')
    matte = replace(shiny, room=replace(shiny.room, floor_depth=True))
    a = ScenarioRenderer(shiny, depth_resolution='vga', noise=False).render(1.0)
    b = ScenarioRenderer(matte, depth_resolution='vga', noise=False).render(1.0)
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.labels, b.labels)
    # the height over the floor (z in odom) of what each pixel of the matte floor's render shows
    v, u = np.nonzero(np.isfinite(b.depth))
    rays = np.stack([(u - a.rgb_camera.cx) / a.rgb_camera.fx, (v - a.rgb_camera.cy) / a.rgb_camera.fy,
                     np.ones(len(u))]) * b.depth[v, u]
    z_odom = (a.t_odom_optical[:3, :3] @ rays + a.t_odom_optical[:3, 3:4])[2]
    lost = np.isnan(a.depth[v, u])
    assert lost.sum() > 0.2 * a.depth.size, 'the floor should fill much of the view'
    assert (np.abs(z_odom[lost]) < 0.01).all() and (b.labels[v[lost], u[lost]] == 0).all(), \
        'only the floor loses its depth'
    assert lost[(np.abs(z_odom) < 1e-4) & (b.labels[v, u] == 0)].all(), 'all the floor loses its depth'
    assert np.array_equal(a.depth[v[~lost], u[~lost]], b.depth[v[~lost], u[~lost]])
    assert [p.visibility for p in a.people] == [p.visibility for p in b.people]
