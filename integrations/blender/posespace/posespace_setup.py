"""posespace region setups outside posespace: read the file `posespace export` writes and turn DOF
values into shape weights with exactly posespace's rule, and joint rotations into DOF values with
exactly posespace's channel conventions.

Pure Python (no Blender, no numpy), so that Blender, Maya, Houdini or a game tool can use the same
file. The weight rule is the README's reference evaluator, with one change a runtime needs: the
simplex search walks from the simplex of the previous call (a slider drag or playback moves a short
way), and falls back to a scan when the walk leaves the hull.

    setups = load_setups("arm.setup.json")        # a list, one per region
    runtime = Evaluator(setups[0])
    weights = runtime.weights([30.0, 10.0, 90.0])  # one per setups[0].shapes

Rotations are quaternions `(w, x, y, z)` of a joint relative to its rest orientation, in the joint's
local frame, as posespace's `rotation_from_channels` makes them and its `channel_from_rotation`
reads them (degrees; Euler with the DOF's rotation order, the triple nearest rest; swing-twist about
the bone axis, local X).
"""

import json
import math
import os
import stat

#: The value of a setup's "format" key.
SETUP_FORMAT = "posespace-region-setup"
#: The newest setup version this evaluator understands.
SUPPORTED_VERSION = 1
#: Barycentric coordinates at or above -INSIDE count as inside.
INSIDE = 1e-12
#: A pose this close to the hull (normalised units) counts as on it.
ON_HULL = 1e-9
#: The largest setup file read (a setup of 8 DOFs and thousands of simplices is a few megabytes).
MAX_FILE_BYTES = 256 * 1024 * 1024

CHANNELS = ("rotate_x", "rotate_y", "rotate_z", "swing_y", "swing_z", "twist_x")
ROTATION_ORDERS = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
MODES = ("clamp", "fade", "radial")


class SetupError(ValueError):
    """A setup file that cannot be used: the message names the file and the place in it."""


# ---------------------------------------------------------------------------------------------
# Reading and checking a setup


class SetupDof:
    """One axis of a region: the joint and channel it reads, its range and its normalisation."""

    __slots__ = ("name", "joint", "channel", "rotation_order", "min", "max", "default", "lo", "hi")

    def __init__(self, name, joint, channel, rotation_order, lo_hi, min_, max_, default):
        self.name = name
        self.joint = joint
        self.channel = channel
        self.rotation_order = rotation_order
        self.min = min_
        self.max = max_
        self.default = default
        self.lo, self.hi = lo_hi


class RegionSetup:
    """A region setup as `posespace export` writes it (see the README's table), checked."""

    def __init__(self, obj, where):
        check = _Checker(where)
        check.object(obj, "")
        #: The setup's JSON object as read (to keep or write out again).
        self.raw = obj
        fmt = check.field(obj, "", "format", str)
        if fmt != SETUP_FORMAT:
            check.fail("format", "is %r, not %r" % (fmt, SETUP_FORMAT))
        version = check.field(obj, "", "version", int)
        if version > SUPPORTED_VERSION:
            check.fail(
                "version",
                "is %d, newer than this evaluator's %d: update the posespace add-on"
                % (version, SUPPORTED_VERSION),
            )
        if version < 1:
            check.fail("version", "is %d, not a setup version" % version)
        self.version = version
        self.region = check.field(obj, "", "region", str)
        self.dofs = []
        for i, d in enumerate(check.field(obj, "", "dofs", list)):
            p = "dofs[%d]" % i
            check.object(d, p)
            channel = check.field(d, p, "channel", str)
            if channel not in CHANNELS:
                check.fail(p + ".channel", "unknown channel %r (one of %s)" % (channel, ", ".join(CHANNELS)))
            order = check.field(d, p, "rotation_order", str)
            if order not in ROTATION_ORDERS:
                check.fail(p + ".rotation_order", "unknown order %r" % order)
            lo_hi = check.numbers(check.field(d, p, "normalisation", list), p + ".normalisation", 2)
            if not lo_hi[1] > lo_hi[0]:
                check.fail(p + ".normalisation", "needs lo < hi")
            self.dofs.append(
                SetupDof(
                    check.field(d, p, "name", str),
                    check.field(d, p, "joint", str),
                    channel,
                    order,
                    lo_hi,
                    check.number(check.field(d, p, "min", None), p + ".min"),
                    check.number(check.field(d, p, "max", None), p + ".max"),
                    check.number(check.field(d, p, "default", None), p + ".default"),
                )
            )
        d = len(self.dofs)
        if d == 0:
            check.fail("dofs", "is empty")
        frame = check.field(obj, "", "working_frame", dict)
        self.origin = check.numbers(check.field(frame, "working_frame", "origin", list), "working_frame.origin", d)
        basis = check.field(frame, "working_frame", "basis", list)
        self.basis = [check.numbers(b, "working_frame.basis[%d]" % r, d) for r, b in enumerate(basis)]
        k = len(self.basis)
        if k > d:
            check.fail("working_frame.basis", "has %d rows for %d DOFs" % (k, d))
        self.k = k
        self.samples = []
        for i, s in enumerate(check.field(obj, "", "samples", list)):
            p = "samples[%d]" % i
            check.object(s, p)
            shape = s.get("shape")
            if shape is not None and not isinstance(shape, str):
                check.fail(p + ".shape", "is not a string or null")
            self.samples.append(
                (check.field(s, p, "name", str), check.numbers(check.field(s, p, "values", list), p + ".values", d), shape)
            )
        n = len(self.samples)
        if n == 0:
            check.fail("samples", "is empty")
        self.vertices = []
        self.members = []
        for i, v in enumerate(check.field(obj, "", "vertices", list)):
            p = "vertices[%d]" % i
            check.object(v, p)
            self.vertices.append(check.numbers(check.field(v, p, "working", list), p + ".working", k))
            members = check.indices(check.field(v, p, "members", list), p + ".members", n)
            if not members:
                check.fail(p + ".members", "is empty")
            self.members.append(members)
        if len(self.vertices) < n:
            check.fail("vertices", "has %d entries for %d samples" % (len(self.vertices), n))
        nv = len(self.vertices)
        self.simplices = [
            check.indices(s, "simplices[%d]" % i, nv, k + 1) for i, s in enumerate(check.field(obj, "", "simplices", list))
        ]
        if not self.simplices:
            check.fail("simplices", "is empty")
        self.hull_facets = [
            check.indices(f, "hull_facets[%d]" % i, nv, k) for i, f in enumerate(check.field(obj, "", "hull_facets", list))
        ]
        if k > 0 and not self.hull_facets:
            check.fail("hull_facets", "is empty")
        self.shapes = [check.string(s, "shapes[%d]" % i) for i, s in enumerate(check.field(obj, "", "shapes", list))]
        rule = check.field(obj, "", "extrapolation", dict)
        self.mode = check.field(rule, "extrapolation", "mode", str)
        if self.mode not in MODES:
            check.fail("extrapolation.mode", "unknown mode %r (one of %s)" % (self.mode, ", ".join(MODES)))
        radius = rule.get("radius")
        rest = rule.get("rest")
        if self.mode == "fade":
            radius = check.number(radius, "extrapolation.radius")
            if not radius > 0.0:
                check.fail("extrapolation.radius", "must be > 0")
        if self.mode in ("fade", "radial"):
            if isinstance(rest, bool) or not isinstance(rest, int) or not 0 <= rest < n:
                check.fail("extrapolation.rest", "must be a sample index below %d" % n)
        self.radius = radius
        self.rest = rest
        # Each sample's weight column (None for a sample without a shape or with an unlisted one).
        self.sample_column = [self.shapes.index(s[2]) if s[2] in self.shapes else None for s in self.samples]


class _Checker:
    """Type checks that report `where: json.path: what is wrong`."""

    def __init__(self, where):
        self.where = where

    def fail(self, path, why):
        raise SetupError("%s: %s: %s" % (self.where, path or "(top level)", why))

    def object(self, value, path):
        if not isinstance(value, dict):
            self.fail(path, "is not an object")

    def field(self, obj, path, key, kind):
        full = "%s.%s" % (path, key) if path else key
        if key not in obj:
            self.fail(full, "is missing")
        value = obj[key]
        if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            self.fail(full, "is not an integer")
        if kind is not None and kind is not int and not isinstance(value, kind):
            self.fail(full, "is not a %s" % {str: "string", list: "list", dict: "object"}.get(kind, str(kind)))
        return value

    def number(self, value, path):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(path, "is not a finite number")
        return float(value)

    def string(self, value, path):
        if not isinstance(value, str):
            self.fail(path, "is not a string")
        return value

    def numbers(self, value, path, count):
        if not isinstance(value, list):
            self.fail(path, "is not a list")
        if len(value) != count:
            self.fail(path, "has %d numbers, expected %d" % (len(value), count))
        return [self.number(x, "%s[%d]" % (path, i)) for i, x in enumerate(value)]

    def indices(self, value, path, bound, count=None):
        if not isinstance(value, list):
            self.fail(path, "is not a list")
        if count is not None and len(value) != count:
            self.fail(path, "has %d indices, expected %d" % (len(value), count))
        for i, x in enumerate(value):
            if isinstance(x, bool) or not isinstance(x, int) or not 0 <= x < bound:
                self.fail("%s[%d]" % (path, i), "is not an index below %d" % bound)
        return list(value)


def parse_setups(text, where="setup"):
    """The setups in JSON `text` (one setup object or an array of them), as a list of RegionSetup.

    Raises SetupError naming `where` and the place of the problem."""
    try:
        data = json.loads(text)
    except ValueError as e:
        line = getattr(e, "lineno", None)
        col = getattr(e, "colno", None)
        place = "%s:%s:%s" % (where, line, col) if line is not None else where
        raise SetupError("%s: not valid JSON: %s" % (place, getattr(e, "msg", str(e)))) from None
    if isinstance(data, list):
        if not data:
            raise SetupError("%s: the array holds no setup" % where)
        return [RegionSetup(obj, "%s: [%d]" % (where, i)) for i, obj in enumerate(data)]
    return [RegionSetup(data, where)]


def load_setups(path):
    """The setups in the file at `path` (a regular file of at most MAX_FILE_BYTES).

    Raises SetupError naming the file for a missing, unreadable, oversized or malformed file."""
    try:
        info = os.stat(path)
        if not stat.S_ISREG(info.st_mode):
            raise SetupError("%s: not a regular file" % path)
        if info.st_size > MAX_FILE_BYTES:
            raise SetupError("%s: %d bytes, more than the %d a setup may have" % (path, info.st_size, MAX_FILE_BYTES))
        with open(path, "rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SetupError("%s: %s" % (path, e.strerror or e)) from None
    if len(raw) > MAX_FILE_BYTES:
        raise SetupError("%s: more than %d bytes" % (path, MAX_FILE_BYTES))
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SetupError("%s: byte %d: not UTF-8" % (path, e.start)) from None
    return parse_setups(text, str(path))


# ---------------------------------------------------------------------------------------------
# Linear algebra


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def _solve(a, b):
    """Solves the square system a x = b by Gaussian elimination with partial pivoting; None if singular."""
    n = len(b)
    a = [row[:] for row in a]
    b = b[:]
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(a[i][c]))
        if abs(a[p][c]) < 1e-300:
            return None
        a[c], a[p] = a[p], a[c]
        b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            for k in range(c, n):
                a[r][k] -= f * a[c][k]
            b[r] -= f * b[c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        s = sum(a[r][k] * x[k] for k in range(r + 1, n))
        x[r] = (b[r] - s) / a[r][r]
    return x


def _affine(points, z):
    """Coefficients (summing to 1) of the point of the affine hull of `points` nearest to `z`."""
    base = points[0]
    edges = [_sub(p, base) for p in points[1:]]
    gram = [[_dot(e, f) for f in edges] for e in edges]
    rhs = [_dot(e, _sub(z, base)) for e in edges]
    mu = _solve(gram, rhs)
    if mu is None:
        return None
    return [1.0 - sum(mu)] + mu


def _bary(points, z):
    """Barycentric coordinates of `z` in the simplex `points` (k + 1 points of k values)."""
    base = points[0]
    k = len(z)
    a = [[points[j + 1][c] - base[c] for j in range(k)] for c in range(k)]
    mu = _solve(a, _sub(z, base))
    if mu is None:
        return None
    return [1.0 - sum(mu)] + mu


def _clamp(lam):
    lam = [max(x, 0.0) for x in lam]
    total = sum(lam)
    if total > 0.0:
        lam = [x / total for x in lam]
    return lam


# ---------------------------------------------------------------------------------------------
# The weight rule


class Evaluator:
    """Turns one region's DOF values into its shape weights, remembering the last simplex."""

    def __init__(self, setup):
        self.setup = setup
        self.last = 0
        # neighbours[s][j]: the simplex across the face of s opposite its vertex j, or -1 (the hull).
        faces = {}
        for s, verts in enumerate(setup.simplices):
            for j in range(len(verts)):
                key = tuple(sorted(verts[:j] + verts[j + 1 :]))
                faces.setdefault(key, []).append((s, j))
        self.neighbours = [[-1] * len(v) for v in setup.simplices]
        for owners in faces.values():
            if len(owners) == 2:
                (s, j), (t, i) = owners
                self.neighbours[s][j] = t
                self.neighbours[t][i] = s

    def _points(self, verts):
        return [self.setup.vertices[v] for v in verts]

    def _inside(self, s, z):
        lam = _bary(self._points(self.setup.simplices[s]), z)
        if lam is not None and all(x >= -INSIDE for x in lam):
            return lam
        return None

    def locate(self, z):
        """(simplex, clamped barycentric coordinates) of the simplex holding working point `z`, or None.

        Walks from the last simplex towards `z` across the face with the most negative coordinate;
        when the walk meets the hull or runs long, a linear scan decides."""
        setup = self.setup
        if setup.k == 0:
            return 0, [1.0]
        s = self.last if self.last < len(setup.simplices) else 0
        for _ in range(len(setup.simplices) + 1):
            lam = _bary(self._points(setup.simplices[s]), z)
            if lam is None:
                break
            j = min(range(len(lam)), key=lambda i: lam[i])
            if lam[j] >= -INSIDE:
                self.last = s
                return s, _clamp(lam)
            nxt = self.neighbours[s][j]
            if nxt < 0:
                break
            s = nxt
        for s in range(len(setup.simplices)):
            lam = self._inside(s, z)
            if lam is not None:
                self.last = s
                return s, _clamp(lam)
        return None

    def _nearest_on_hull(self, z):
        setup = self.setup
        best = (0, [], math.inf)
        for f, verts in enumerate(setup.hull_facets):
            m = len(verts)
            for mask in range(1, 1 << m):
                subset = [j for j in range(m) if mask & (1 << j)]
                mu = _affine([setup.vertices[verts[j]] for j in subset], z)
                if mu is None or any(x < -INSIDE for x in mu):
                    continue
                lam = [0.0] * m
                for j, x in zip(subset, mu):
                    lam[j] = x
                lam = _clamp(lam)
                point = [sum(lam[j] * setup.vertices[verts[j]][c] for j in range(m)) for c in range(len(z))]
                dist = math.sqrt(sum(e * e for e in _sub(point, z)))
                if dist < best[2]:
                    best = (f, lam, dist)
        return best

    def _radial_exit(self, r, z):
        setup = self.setup
        k = len(z)
        for verts in setup.hull_facets:
            # Unknowns (mu_1..mu_k, t): sum mu_j F_j - t (z - r) = r, sum mu_j = 1.
            a = [[0.0] * (k + 1) for _ in range(k + 1)]
            b = [0.0] * (k + 1)
            for c in range(k):
                for j, v in enumerate(verts):
                    a[c][j] = setup.vertices[v][c]
                a[c][k] = -(z[c] - r[c])
                b[c] = r[c]
            for j in range(k):
                a[k][j] = 1.0
            b[k] = 1.0
            x = _solve(a, b)
            if x is None:
                continue
            t = x[k]
            mu = x[:k]
            if -INSIDE <= t <= 1.0 + INSIDE and all(m >= -INSIDE for m in mu):
                return verts, _clamp(mu)
        return None

    def _spread(self, verts, lam, scale, w):
        for v, x in zip(verts, lam):
            members = self.setup.members[v]
            for m in members:
                w[m] += scale * x / len(members)

    def sample_weights(self, pose):
        """The weight of every sample at `pose` (one value per DOF, in the DOFs' units)."""
        setup = self.setup
        if len(pose) != len(setup.dofs):
            raise ValueError("%d values for %d DOFs" % (len(pose), len(setup.dofs)))
        u = [(x - d.lo) / (d.hi - d.lo) for x, d in zip(pose, setup.dofs)]
        delta = _sub(u, setup.origin)
        z = [_dot(b, delta) for b in setup.basis]
        residual = delta[:]
        for b, zr in zip(setup.basis, z):
            for c in range(len(residual)):
                residual[c] -= zr * b[c]
        off = math.sqrt(_dot(residual, residual))
        found = self.locate(z)
        if found is not None:
            verts, lam, inside, d_in = setup.simplices[found[0]], found[1], True, 0.0
        else:
            f, lam, d_in = self._nearest_on_hull(z)
            verts, inside = setup.hull_facets[f], False
        dist = math.hypot(off, d_in)
        w = [0.0] * len(setup.samples)
        if setup.mode == "fade" and dist > ON_HULL:
            t = min(dist / setup.radius, 1.0)
            fade = t * t * (3.0 - 2.0 * t)
            self._spread(verts, lam, 1.0 - fade, w)
            w[setup.rest] += fade
        elif setup.mode == "radial" and dist > ON_HULL and not inside:
            exit_ = self._radial_exit(setup.vertices[setup.rest], z)
            if exit_ is not None:
                self._spread(exit_[0], exit_[1], 1.0, w)
            else:
                self._spread(verts, lam, 1.0, w)
        else:
            self._spread(verts, lam, 1.0, w)
        return w

    def weights(self, pose):
        """The weight of every shape of the setup (in `setup.shapes` order) at `pose`."""
        out = [0.0] * len(self.setup.shapes)
        for column, x in zip(self.setup.sample_column, self.sample_weights(pose)):
            if column is not None:
                out[column] += x
        return out


# ---------------------------------------------------------------------------------------------
# Rotations: quaternions (w, x, y, z) relative to rest, in the joint's local frame


def quat_mul(a, b):
    """The Hamilton product a * b (apply b, then a)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quat_conj(q):
    """The conjugate (the inverse of a unit quaternion)."""
    return (q[0], -q[1], -q[2], -q[3])


def quat_normalize(q):
    """q scaled to unit length (the identity for a zero quaternion)."""
    n = math.sqrt(sum(x * x for x in q))
    if n == 0.0 or not math.isfinite(n):
        return (1.0, 0.0, 0.0, 0.0)
    return tuple(x / n for x in q)


def quat_axis_angle(axis, angle):
    """The rotation by `angle` radians about unit `axis` (0 = X, 1 = Y, 2 = Z)."""
    q = [math.cos(angle / 2.0), 0.0, 0.0, 0.0]
    q[1 + axis] = math.sin(angle / 2.0)
    return tuple(q)


def quat_from_scaled_axis(v):
    """The rotation by |v| radians about v."""
    angle = math.sqrt(sum(x * x for x in v))
    if angle == 0.0:
        return (1.0, 0.0, 0.0, 0.0)
    s = math.sin(angle / 2.0) / angle
    return (math.cos(angle / 2.0), v[0] * s, v[1] * s, v[2] * s)


def quat_to_matrix(q):
    """The 3x3 rotation matrix (rows) of unit quaternion q."""
    w, x, y, z = q
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]


def order_axes(order):
    """The three axes of an Euler order in application order (0 = X, 1 = Y, 2 = Z): "xyz" rotates
    about X first, then Y, then Z, all about the rest axes (Maya's convention, and Blender's)."""
    return ["xyz".index(c) for c in order]


def _wrap(a):
    a = math.fmod(a, 360.0)
    if a > 180.0:
        a -= 360.0
    elif a < -180.0:
        a += 360.0
    return a


def euler_from_quat(q, order):
    """The Euler angles of q (degrees, in application order) with the middle one in [-90, 90]."""
    i, j, k = order_axes(order)
    s = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    m = quat_to_matrix(quat_normalize(q))
    beta = math.asin(max(-1.0, min(1.0, -s * m[k][i])))
    alpha = math.atan2(s * m[k][j], m[k][k])
    gamma = math.atan2(s * m[j][i], m[i][i])
    return [math.degrees(alpha), math.degrees(beta), math.degrees(gamma)]


def euler_nearest_rest(q, order):
    """Of the two Euler triples of q, the one nearer rest (smaller sum of squares), as posespace
    reads it: a hinge bent past 90 degrees about the middle axis reads back correctly."""
    first = euler_from_quat(q, order)
    second = [_wrap(first[0] + 180.0), _wrap(180.0 - first[1]), _wrap(first[2] + 180.0)]
    if sum(x * x for x in second) < sum(x * x for x in first):
        return second
    return first


def swing_twist(q):
    """(swing, twist) with q = swing * twist, twist about local X, shortest-arc representatives."""
    q = quat_normalize(q)
    if q[0] < 0.0:
        q = tuple(-x for x in q)
    length = math.hypot(q[0], q[1])
    twist = (1.0, 0.0, 0.0, 0.0) if length < 1e-9 else (q[0] / length, q[1] / length, 0.0, 0.0)
    return quat_mul(q, quat_conj(twist)), twist


def _scaled_axis(q):
    v = q[1:]
    length = math.sqrt(sum(x * x for x in v))
    if length < 1e-8:
        return (0.0, 0.0, 0.0)
    angle = 2.0 * math.atan2(length, q[0])
    return tuple(x / length * angle for x in v)


def channel_from_rotation(q, channel, order="xyz"):
    """The value (degrees) of `channel` in rotation q (relative to rest, joint-local), posespace's way."""
    q = quat_normalize(q)
    if channel in ("swing_y", "swing_z", "twist_x"):
        swing, twist = swing_twist(q)
        if channel == "twist_x":
            return _wrap(math.degrees(2.0 * math.atan2(twist[1], twist[0])))
        v = _scaled_axis(swing)
        return math.degrees(v[1] if channel == "swing_y" else v[2])
    angles = euler_nearest_rest(q, order)
    axis = {"rotate_x": 0, "rotate_y": 1, "rotate_z": 2}[channel]
    return angles[order_axes(order).index(axis)]


def rotation_from_channels(values, order="xyz"):
    """The rotation relative to rest that `values` ({channel: degrees}) describe, posespace's way:
    the swing-twist part (swing from its rotation vector, then twist about X) applied after the
    Euler part."""
    euler = [values.get("rotate_x", 0.0), values.get("rotate_y", 0.0), values.get("rotate_z", 0.0)]
    swing = quat_from_scaled_axis(
        (0.0, math.radians(values.get("swing_y", 0.0)), math.radians(values.get("swing_z", 0.0)))
    )
    st = quat_mul(swing, quat_axis_angle(0, math.radians(values.get("twist_x", 0.0))))
    e = (1.0, 0.0, 0.0, 0.0)
    for axis in order_axes(order):
        e = quat_mul(quat_axis_angle(axis, math.radians(euler[axis])), e)
    return quat_mul(st, e)


def dof_values(setup, rotations):
    """The DOF values of `setup` for joint rotations `rotations` ({joint: quaternion relative to
    rest}); a DOF whose joint is absent takes its default."""
    out = []
    for d in setup.dofs:
        q = rotations.get(d.joint)
        out.append(d.default if q is None else channel_from_rotation(q, d.channel, d.rotation_order))
    return out
