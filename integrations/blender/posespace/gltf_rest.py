"""The rest orientation of every node of a glTF file (.glb or .gltf), by name, in pure Python.

posespace reads a joint's rotation in its glTF node's local frame. Blender's glTF importer turns each
node into a bone whose axes may be turned (its "Bone Dir" heuristic points +Y at a child), so the
add-on needs the node's own rest frame to undo that turn.
"""

import json
import math
import struct

from .posespace_setup import SetupError, quat_mul, quat_normalize

#: The largest glTF JSON read.
MAX_JSON_BYTES = 64 * 1024 * 1024


def _gltf_json(path):
    try:
        with open(path, "rb") as f:
            head = f.read(12)
            if head[:4] == b"glTF":
                if len(head) < 12:
                    raise SetupError("%s: truncated glb header" % path)
                chunk = f.read(8)
                if len(chunk) < 8:
                    raise SetupError("%s: truncated glb chunk header" % path)
                length, kind = struct.unpack("<II", chunk)
                if kind != 0x4E4F534A:
                    raise SetupError("%s: the first glb chunk is not JSON" % path)
                if length > MAX_JSON_BYTES:
                    raise SetupError("%s: a JSON chunk of %d bytes" % (path, length))
                raw = f.read(length)
                if len(raw) < length:
                    raise SetupError("%s: truncated JSON chunk" % path)
            else:
                raw = head + f.read(MAX_JSON_BYTES + 1)
                if len(raw) > MAX_JSON_BYTES:
                    raise SetupError("%s: more than %d bytes of JSON" % (path, MAX_JSON_BYTES))
    except OSError as e:
        raise SetupError("%s: %s" % (path, e.strerror or e)) from None
    try:
        return json.loads(raw.decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        raise SetupError("%s: not glTF JSON: %s" % (path, e)) from None


def _matrix_rotation(m):
    """The rotation (w, x, y, z) of a column-major 4x4 glTF matrix (its scale divided out)."""
    cols = [m[0:3], m[4:7], m[8:11]]
    cols = [[c / (math.sqrt(sum(x * x for x in col)) or 1.0) for c in col] for col in cols]
    r = [[cols[j][i] for j in range(3)] for i in range(3)]  # rows
    trace = r[0][0] + r[1][1] + r[2][2]
    if trace > 0.0:
        s = math.sqrt(trace + 1.0) * 2.0
        q = (0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s)
    elif r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2.0
        q = ((r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s)
    elif r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2.0
        q = ((r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s)
    else:
        s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2.0
        q = ((r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s)
    return quat_normalize(q)


def node_world_rotations(path):
    """{node name: world rest rotation (w, x, y, z) in glTF axes} for every named node of the file."""
    data = _gltf_json(path)
    nodes = data.get("nodes") if isinstance(data, dict) else None
    if not isinstance(nodes, list):
        raise SetupError("%s: no nodes" % path)
    local = []
    parent = [None] * len(nodes)
    for i, node in enumerate(nodes):
        if not isinstance(node, dict):
            raise SetupError("%s: nodes[%d] is not an object" % (path, i))
        if isinstance(node.get("matrix"), list) and len(node["matrix"]) == 16:
            q = _matrix_rotation([float(x) for x in node["matrix"]])
        elif isinstance(node.get("rotation"), list) and len(node["rotation"]) == 4:
            x, y, z, w = (float(v) for v in node["rotation"])
            q = quat_normalize((w, x, y, z))
        else:
            q = (1.0, 0.0, 0.0, 0.0)
        local.append(q)
        for c in node.get("children", []) or []:
            if isinstance(c, int) and 0 <= c < len(nodes) and parent[c] is None and c != i:
                parent[c] = i
    out = {}
    for i, node in enumerate(nodes):
        q, at, steps = local[i], parent[i], 0
        while at is not None and steps <= len(nodes):  # a cycle cannot loop for ever
            q = quat_mul(local[at], q)
            at, steps = parent[at], steps + 1
        name = node.get("name")
        if isinstance(name, str) and name not in out:
            out[name] = q
    return out
