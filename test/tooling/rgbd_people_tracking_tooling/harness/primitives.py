"""Ray-cast solids: ellipsoids, capsules, capped cylinders and oriented boxes.

The renderer expresses every primitive in the camera's optical frame, where the ray of pixel (u, v)
starts at the origin with direction (X, Y, 1), X = (u - cx) / fx, Y = (v - cy) / fy. With that
direction the ray parameter t of a hit *is* the hit's depth z, so one intersection gives both the
depth image and the z-buffer key. Arguments X (1, w) and Y (h, 1) broadcast to the pixel block of a
primitive's screen rectangle; R2 = X^2 + Y^2 + 1 is the squared ray length.

`intersect` returns (t, shade, tone): t is the depth (inf where the ray misses), shade the Lambert
factor n.L of the unit surface normal with the light direction (camera frame), and tone a boolean
mask of pixels that take the primitive's second colour (hair on a head), or None.
"""
import numpy as np

NEAR_PLANE = 0.05  # metres; anything closer to the camera plane is not drawn
FLOAT = np.float32


def _linear(coefficients, X, Y):
    """a*X + b*Y + c over the pixel block, for a ray-linear quantity (a, b, c)."""
    a, b, c = coefficients
    return (FLOAT(a) * X + FLOAT(c)) + FLOAT(b) * Y


def _sphere_bounds(center, spread, camera):
    """Pixel bounds (u0, u1, v0, v1) of the projection of an ellipsoid with centre `center` and
    W = R S^2 R^T `spread`, from the planes through the camera tangent to it; None when behind the
    camera, the full image when it straddles the camera plane."""
    cz = center[2]
    half_z = np.sqrt(spread[2, 2])
    if cz + half_z < NEAR_PLANE:
        return None
    if cz - half_z <= NEAR_PLANE:
        return (-np.inf, np.inf, -np.inf, np.inf)
    bounds = []
    for axis, focal, principal in ((0, camera.fx, camera.cx), (1, camera.fy, camera.cy)):
        c_a = center[axis]
        # plane through the origin with normal (focal, 0, -a) (or the y analogue) tangent to it
        qa = cz * cz - spread[2, 2]
        qb = -2.0 * focal * (c_a * cz - spread[axis, 2])
        qc = focal * focal * (c_a * c_a - spread[axis, axis])
        disc = max(qb * qb - 4.0 * qa * qc, 0.0)
        root = np.sqrt(disc)
        lo, hi = (-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)
        bounds.extend([principal + lo, principal + hi])
    return tuple(bounds)


def union_bounds(first, second):
    if first is None:
        return second
    if second is None:
        return first
    return (min(first[0], second[0]), max(first[1], second[1]),
            min(first[2], second[2]), max(first[3], second[3]))


class Ellipsoid:
    """Points c + R diag(semi_axes) q with |q| <= 1. `tone_axis`/`tone_threshold`: the surface
    where q . tone_axis > tone_threshold takes the second colour (tone_axis in the local frame)."""
    kind = 'ellipsoid'

    def __init__(self, center, rotation, semi_axes, color, tone_color=None, tone_axis=None,
                 tone_threshold=0.0):
        self.center = np.asarray(center, dtype=float)
        self.rotation = np.asarray(rotation, dtype=float)
        self.semi_axes = np.asarray(semi_axes, dtype=float)
        self.color = color
        self.tone_color = tone_color
        self.tone_axis = None if tone_axis is None else np.asarray(tone_axis, dtype=float)
        self.tone_threshold = tone_threshold

    def transformed(self, rotation, translation):
        return Ellipsoid(rotation @ self.center + translation, rotation @ self.rotation,
                         self.semi_axes, self.color, self.tone_color, self.tone_axis,
                         self.tone_threshold)

    def lowest_z(self):
        spread = self.rotation @ np.diag(self.semi_axes ** 2) @ self.rotation.T
        return self.center[2] - np.sqrt(spread[2, 2])

    def highest_z(self):
        spread = self.rotation @ np.diag(self.semi_axes ** 2) @ self.rotation.T
        return self.center[2] + np.sqrt(spread[2, 2])

    def pixel_bounds(self, camera):
        spread = self.rotation @ np.diag(self.semi_axes ** 2) @ self.rotation.T
        return _sphere_bounds(self.center, spread, camera)

    def intersect(self, X, Y, R2, light):
        # unit-sphere space: q(t) = t * (M d) - M c with M = S^-1 R^T
        M = (self.rotation / self.semi_axes).T
        e = M @ self.center
        m0 = _linear(M[0], X, Y)
        m1 = _linear(M[1], X, Y)
        m2 = _linear(M[2], X, Y)
        qa = m0 * m0 + m1 * m1 + m2 * m2
        qb = _linear(M.T @ e, X, Y)                     # (M d) . e, linear in the ray
        qc = FLOAT(e @ e - 1.0)
        disc = qb * qb - qa * qc
        hit = disc >= 0.0
        t = (qb - np.sqrt(np.maximum(disc, 0.0))) / qa
        t = np.where(hit & (t > NEAR_PLANE), t, FLOAT(np.inf))
        q0 = t * m0 - FLOAT(e[0])
        q1 = t * m1 - FLOAT(e[1])
        q2 = t * m2 - FLOAT(e[2])
        # normal = R S^-1 q (unnormalized); n.L and |n| from its components
        N = self.rotation / self.semi_axes
        n0 = FLOAT(N[0, 0]) * q0 + FLOAT(N[0, 1]) * q1 + FLOAT(N[0, 2]) * q2
        n1 = FLOAT(N[1, 0]) * q0 + FLOAT(N[1, 1]) * q1 + FLOAT(N[1, 2]) * q2
        n2 = FLOAT(N[2, 0]) * q0 + FLOAT(N[2, 1]) * q1 + FLOAT(N[2, 2]) * q2
        shade = (FLOAT(light[0]) * n0 + FLOAT(light[1]) * n1 + FLOAT(light[2]) * n2) / \
            np.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + FLOAT(1e-12))
        tone = None
        if self.tone_color is not None:
            a = self.tone_axis
            tone = (FLOAT(a[0]) * q0 + FLOAT(a[1]) * q1 + FLOAT(a[2]) * q2) > FLOAT(self.tone_threshold)
        return t, shade, tone


class _AroundSegment:
    """What a capsule and a cylinder share: a solid of `radius` around the segment a-b."""

    def __init__(self, a, b, radius, color):
        self.a = np.asarray(a, dtype=float)
        self.b = np.asarray(b, dtype=float)
        self.radius = float(radius)
        self.color = color

    def transformed(self, rotation, translation):
        return type(self)(rotation @ self.a + translation, rotation @ self.b + translation, self.radius, self.color)

    def lowest_z(self):
        return min(self.a[2], self.b[2]) - self.radius

    def highest_z(self):
        return max(self.a[2], self.b[2]) + self.radius

    def pixel_bounds(self, camera):
        spread = np.eye(3) * self.radius ** 2
        return union_bounds(_sphere_bounds(self.a, spread, camera), _sphere_bounds(self.b, spread, camera))


class Capsule(_AroundSegment):
    """All points within `radius` of the segment a-b."""
    kind = 'capsule'

    def intersect(self, X, Y, R2, light):
        pa, radius = self.a, self.radius
        ba = self.b - pa
        baba = ba @ ba
        baoa = -(ba @ pa)
        bard = _linear(ba, X, Y)
        rdoa = -_linear(pa, X, Y)
        qa = FLOAT(baba) * R2 - bard * bard
        qb = FLOAT(baba) * rdoa - FLOAT(baoa) * bard
        qc = FLOAT(baba * (pa @ pa) - baoa * baoa - radius * radius * baba)
        disc = qb * qb - qa * qc
        t = (-qb - np.sqrt(np.maximum(disc, 0.0))) / np.maximum(qa, FLOAT(1e-12))
        y = FLOAT(baoa) + t * bard
        body = (disc >= 0.0) & (y > 0.0) & (y < FLOAT(baba))
        # end caps: spheres at a (y <= 0) and b (y >= |ba|^2)
        low_cap = y <= 0.0
        cap_b = np.where(low_cap, -rdoa, _linear(self.b, X, Y))     # d . centre of the cap
        cap_cc = np.where(low_cap, FLOAT(pa @ pa - radius * radius),
                          FLOAT(self.b @ self.b - radius * radius))
        cap_disc = cap_b * cap_b - R2 * cap_cc
        cap_t = (cap_b - np.sqrt(np.maximum(cap_disc, 0.0))) / R2
        cap_hit = (~body) & (cap_disc >= 0.0)
        t = np.where(body, t, np.where(cap_hit, cap_t, FLOAT(np.inf)))
        t = np.where(t > NEAR_PLANE, t, FLOAT(np.inf))
        # n.L: body normal (p - a - ba*y/baba)/r, cap normal (p - centre)/r, p = t*d
        rdl = _linear(light, X, Y)
        y_clamped = np.clip(t * bard + FLOAT(baoa), 0.0, FLOAT(baba)) / FLOAT(baba)
        axis_l = FLOAT(pa @ light) + y_clamped * FLOAT(ba @ light)
        shade = (t * rdl - axis_l) / FLOAT(radius)
        return t, shade, None


class Cylinder(_AroundSegment):
    """A capped cylinder of `radius` around the segment a-b (flat ends)."""
    kind = 'cylinder'

    def intersect(self, X, Y, R2, light):
        pa, radius = self.a, self.radius
        ba = self.b - pa
        baba = ba @ ba
        baoc = -(ba @ pa)
        bard = _linear(ba, X, Y)
        ocrd = -_linear(pa, X, Y)
        k2 = FLOAT(baba) * R2 - bard * bard
        k1 = FLOAT(baba) * ocrd - FLOAT(baoc) * bard
        k0 = FLOAT(baba * (pa @ pa) - baoc * baoc - radius * radius * baba)
        disc = k1 * k1 - k2 * k0
        root = np.sqrt(np.maximum(disc, 0.0))
        t = (-k1 - root) / np.maximum(k2, FLOAT(1e-12))
        y = FLOAT(baoc) + t * bard
        body = (disc >= 0.0) & (y > 0.0) & (y < FLOAT(baba))
        cap_level = np.where(y < 0.0, FLOAT(0.0), FLOAT(baba))
        with np.errstate(divide='ignore', invalid='ignore'):
            cap_t = (cap_level - FLOAT(baoc)) / bard
        cap_hit = (~body) & (disc >= 0.0) & (np.abs(k1 + k2 * cap_t) < root)
        t = np.where(body, t, np.where(cap_hit, cap_t, FLOAT(np.inf)))
        t = np.where(t > NEAR_PLANE, t, FLOAT(np.inf))
        rdl = _linear(light, X, Y)
        axis_l = FLOAT(ba @ light / np.sqrt(baba))
        y_rel = (t * bard + FLOAT(baoc)) / FLOAT(baba)
        side = (t * rdl - FLOAT(pa @ light) - y_rel * FLOAT(ba @ light)) / FLOAT(radius)
        shade = np.where(body, side, np.where(cap_level > 0.0, axis_l, -axis_l))
        return t, shade, None


class Box:
    """An oriented box: centre, rotation (columns = box axes) and half extents."""
    kind = 'box'

    def __init__(self, center, rotation, half_extents, color):
        self.center = np.asarray(center, dtype=float)
        self.rotation = np.asarray(rotation, dtype=float)
        self.half_extents = np.asarray(half_extents, dtype=float)
        self.color = color

    def transformed(self, rotation, translation):
        return Box(rotation @ self.center + translation, rotation @ self.rotation,
                   self.half_extents, self.color)

    def corners(self):
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return self.center + (signs * self.half_extents) @ self.rotation.T

    def lowest_z(self):
        return self.corners()[:, 2].min()

    def highest_z(self):
        return self.corners()[:, 2].max()

    def pixel_bounds(self, camera):
        corners = self.corners()
        if corners[:, 2].max() < NEAR_PLANE:
            return None
        if corners[:, 2].min() <= NEAR_PLANE:
            return (-np.inf, np.inf, -np.inf, np.inf)
        pixels = camera.project(corners)
        return (pixels[:, 0].min(), pixels[:, 0].max(), pixels[:, 1].min(), pixels[:, 1].max())

    def intersect(self, X, Y, R2, light):
        local_origin = -(self.rotation.T @ self.center)
        t_near = None
        t_far = None
        near_axis = None
        with np.errstate(divide='ignore', invalid='ignore'):
            for axis in range(3):
                direction = _linear(self.rotation[:, axis], X, Y)
                inverse = FLOAT(1.0) / direction
                t1 = (FLOAT(-self.half_extents[axis] - local_origin[axis])) * inverse
                t2 = (FLOAT(self.half_extents[axis] - local_origin[axis])) * inverse
                lo = np.minimum(t1, t2)
                hi = np.maximum(t1, t2)
                # the face hit first faces the camera: its normal is -sign(direction) * axis
                facing = np.where(direction > 0.0, FLOAT(-1.0), FLOAT(1.0)) * FLOAT(self.rotation[:, axis] @ light)
                if t_near is None:
                    t_near, t_far, near_axis = lo, hi, facing
                else:
                    later = lo > t_near
                    near_axis = np.where(later, facing, near_axis)
                    t_near = np.maximum(t_near, lo)
                    t_far = np.minimum(t_far, hi)
        hit = (t_near <= t_far) & (t_near > NEAR_PLANE)
        t = np.where(hit, t_near, FLOAT(np.inf))
        return t, near_axis, None
