"""A Motion as an animated glTF 2.0 scene: `.gltf` (JSON, the buffer embedded as a data URI) or `.glb` (binary).

One node per body at the scene's top (no root node, nor a scene name, that could take a body's name),
carrying the body's display shapes as one mesh (a primitive per shape, a material per colour); one
animation with a translation and, where the Motion has them, a rotation sampler per body (LINEAR, keyed
at the Motion's sample times). Body poses are world poses, so the body nodes have no parent, and each
node's animated pose is its world pose.
"""

from __future__ import annotations

import base64
import json
import struct

import numpy as np

from physanim.models.geometry import BodyDisplay
from physanim.models.schema import Model
from physanim.motion.document import Motion
from physanim.motion.export import Format, NotExportable
from physanim.motion.export.meshes import geometry_mesh, rotation_matrix

FLOAT, UINT8, UINT16, UINT32 = 5126, 5121, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
GLB_MAGIC, GLB_JSON, GLB_BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
# what bodies.js gives MeshStandardMaterial, so the figure is lit as on the page
ROUGHNESS, METALNESS = 0.45, 0.1
SKIN_COLOUR, SKIN_OPACITY = "#6f9fc9", 0.85  # skin.js's


class Buffer:
    """The one binary buffer, its views and accessors; each view starts on a 4-byte boundary."""

    def __init__(self) -> None:
        self.chunks: list[bytes] = []
        self.length = 0
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def accessor(self, array: np.ndarray, kind: str, *, target: int | None = None, bounds: bool = False) -> int:
        component = {np.dtype(np.float32): FLOAT, np.dtype(np.uint8): UINT8, np.dtype(np.uint16): UINT16,
                     np.dtype(np.uint32): UINT32}[array.dtype]
        data = np.ascontiguousarray(array).tobytes()
        view = {"buffer": 0, "byteOffset": self.length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.views.append(view)
        self.chunks.append(data + b"\0" * (-len(data) % 4))
        self.length += len(data) + (-len(data) % 4)
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[kind]
        rows = array.reshape(-1, width)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "count": len(rows), "type": kind}
        if bounds:  # required on positions and animation inputs
            accessor["min"] = rows.min(axis=0).tolist()
            accessor["max"] = rows.max(axis=0).tolist()
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def data(self) -> bytes:
        return b"".join(self.chunks)


def linear_rgb(hex_colour: str) -> list[float]:
    """glTF's baseColorFactor is linear; the model's colours are sRGB, as three.js reads a '#rrggbb'."""
    srgb = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0
    lin = np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)
    return [round(float(v), 6) for v in lin] + [1.0]


def keyframes(times: list[float]) -> np.ndarray:
    """Indices of the samples that become keyframes: glTF wants strictly increasing times (in float32), so of
    samples sharing a time (a phase boundary written twice) the last is kept, the pose the page shows from then."""
    t = np.asarray(times, dtype=np.float32)
    return np.flatnonzero(np.append(t[1:] > t[:-1], True))


def continuous(quaternions: np.ndarray) -> np.ndarray:
    """[w, x, y, z] rows -> unit [x, y, z, w] rows, each on the hemisphere of the one before (q and -q are the
    same rotation; LINEAR rotation is a slerp between neighbours, which then takes the short way)."""
    q = quaternions[:, [1, 2, 3, 0]] / np.linalg.norm(quaternions, axis=1, keepdims=True)
    flips = np.cumsum(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0) % 2
    q[1:][flips == 1] *= -1
    return q


def mesh(body: BodyDisplay, buffer: Buffer, materials: dict[str, int]) -> dict:
    primitives = []
    for g in body.geometry:
        shape = geometry_mesh(g)
        index_type = np.uint16 if len(shape.positions) < 65535 else np.uint32
        vertices = {"target": ARRAY_BUFFER}
        primitives.append({
            "attributes": {
                "POSITION": buffer.accessor(shape.positions.astype(np.float32), "VEC3", **vertices, bounds=True),
                "NORMAL": buffer.accessor(shape.normals.astype(np.float32), "VEC3", **vertices),
            },
            "indices": buffer.accessor(shape.triangles.astype(index_type).ravel(), "SCALAR",
                                       target=ELEMENT_ARRAY_BUFFER),
            "material": materials.setdefault(g.color.lower(), len(materials)),
        })
    return {"name": body.name, "primitives": primitives}


def skin(motion: Motion, keep: np.ndarray, nodes: list[dict], buffer: Buffer) -> tuple[dict, dict, dict]:
    """A mass-spring body's surface as a skinned mesh: each vertex is one node of the body, bound with weight 1
    to that node's glTF node, so the skin follows the nodes' animation exactly. Bound at the first keyframe
    (inverse bind matrices: the inverse of each node's pose then). Normals are the first keyframe's: a
    skinned normal turns only with its joint, and these joints only move, so the shading does not follow the
    bending (the page recomputes them at every seek). Returns the joints' root node, the mesh and the skin."""
    index = {node["name"]: k for k, node in enumerate(nodes)}
    missing = [name for name in motion.surface.nodes if name not in motion.bodies]
    if missing:
        raise NotExportable(f"the surface's nodes {missing[:3]} have no poses in the motion: no skin can follow them")
    joints = [index[name] for name in motion.surface.nodes]
    tracks = [motion.bodies[name] for name in motion.surface.nodes]
    bind = np.array([t.position[keep[0]] for t in tracks])
    faces = np.asarray(motion.surface.faces)
    a, b, c = (bind[faces[:, k]] for k in range(3))
    normals = np.zeros_like(bind)
    for k in range(3):  # area-weighted: the cross product's length is twice the triangle's area
        np.add.at(normals, faces[:, k], np.cross(b - a, c - a))
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    turns = np.array([rotation_matrix(*t.quaternion[keep[0]]) if t.quaternion else np.eye(3) for t in tracks])
    inverse_bind = np.tile(np.eye(4), (len(joints), 1, 1))  # (R, p)^-1 = (R^T, -R^T p)
    inverse_bind[:, :3, :3] = turns.transpose(0, 2, 1)
    inverse_bind[:, :3, 3] = -np.einsum("kji,kj->ki", turns, bind)
    influences = np.zeros((len(joints), 4), dtype=np.uint8 if len(joints) < 256 else np.uint16)
    influences[:, 0] = np.arange(len(joints))
    weights = np.zeros((len(joints), 4), dtype=np.float32)
    weights[:, 0] = 1.0
    vertices = {"target": ARRAY_BUFFER}
    primitive = {
        "attributes": {
            "POSITION": buffer.accessor(bind.astype(np.float32), "VEC3", **vertices, bounds=True),
            "NORMAL": buffer.accessor(normals.astype(np.float32), "VEC3", **vertices),
            "JOINTS_0": buffer.accessor(influences, "VEC4", **vertices),
            "WEIGHTS_0": buffer.accessor(weights, "VEC4", **vertices),
        },
        "indices": buffer.accessor(faces.astype(np.uint32 if len(joints) >= 65535 else np.uint16).ravel(), "SCALAR",
                                   target=ELEMENT_ARRAY_BUFFER),
    }
    root = {"name": f"{motion.model.name} nodes", "children": joints}  # a skin's joints need a common root
    matrices = buffer.accessor(inverse_bind.transpose(0, 2, 1).astype(np.float32).ravel(), "MAT4")  # column-major
    return root, {"name": f"{motion.model.name} skin", "primitives": [primitive]}, \
        {"joints": joints, "skeleton": len(nodes), "inverseBindMatrices": matrices}


def document(motion: Motion) -> tuple[dict, bytes]:
    """The glTF JSON (without its buffer's uri) and the buffer's bytes."""
    if not motion.bodies:
        raise NotExportable(f"a {motion.kind} motion has no bodies to draw, so there is no scene to write as glTF")
    if motion.times[0] < 0.0:
        raise NotExportable(f"the motion starts at t = {motion.times[0]} s; glTF animation times cannot be negative")
    shapes = {b.name: b for b in motion.model.bodies}
    names = [b.name for b in motion.model.bodies if b.name in motion.bodies or b.geometry] + \
        [name for name in motion.bodies if name not in shapes]
    buffer, materials = Buffer(), {}
    nodes: list[dict] = []
    meshes: list[dict] = []
    keep = keyframes(motion.times)
    times = buffer.accessor(np.asarray(motion.times, dtype=np.float32)[keep], "SCALAR", bounds=True)
    samplers: list[dict] = []
    channels: list[dict] = []
    for name in names:
        node: dict = {"name": name}
        if shapes.get(name) and shapes[name].geometry:
            node["mesh"] = len(meshes)
            meshes.append(mesh(shapes[name], buffer, materials))
        track = motion.bodies.get(name)
        if track is not None:
            paths = {"translation": np.asarray(track.position, dtype=np.float64)[keep]}
            if track.quaternion:
                paths["rotation"] = continuous(np.asarray(track.quaternion, dtype=np.float64)[keep])
            for path, values in paths.items():
                node[path] = values[0].tolist()  # a viewer that does not play shows the first pose
                output = buffer.accessor(values.astype(np.float32), "VEC3" if path == "translation" else "VEC4")
                channels.append({"sampler": len(samplers), "target": {"node": len(nodes), "path": path}})
                samplers.append({"input": times, "output": output, "interpolation": "LINEAR"})
        nodes.append(node)
    gltf_materials = [{"name": colour, "pbrMetallicRoughness": {
        "baseColorFactor": linear_rgb(colour), "metallicFactor": METALNESS, "roughnessFactor": ROUGHNESS}}
        for colour in materials]
    top, skins = list(range(len(nodes))), []
    if motion.surface is not None and motion.surface.faces:
        root, skin_mesh, skinning = skin(motion, keep, nodes, buffer)
        top = [k for k in top if k not in set(root["children"])] + [len(nodes), len(nodes) + 1]
        skin_mesh["primitives"][0]["material"] = len(gltf_materials)
        gltf_materials.append({"name": "skin", "doubleSided": True, "alphaMode": "BLEND", "pbrMetallicRoughness": {
            "baseColorFactor": linear_rgb(SKIN_COLOUR)[:3] + [SKIN_OPACITY], "metallicFactor": 0.05,
            "roughnessFactor": 0.5}})
        nodes += [root, {"name": skin_mesh["name"], "mesh": len(meshes), "skin": 0}]
        meshes.append(skin_mesh)
        skins.append(skinning)
    gltf = {
        "asset": {"version": "2.0", "generator": "physanim",
                  "extras": {"physanim": {"kind": motion.kind, "model": motion.model.name}}},
        "scene": 0,
        "scenes": [{"nodes": top}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": gltf_materials,
        "skins": skins,
        "animations": [{"name": motion.kind, "samplers": samplers, "channels": channels}] if channels else [],
        "bufferViews": buffer.views,
        "accessors": buffer.accessors,
        "buffers": [{"byteLength": buffer.length}],
    }
    return {key: value for key, value in gltf.items() if value != []}, buffer.data()


def write_gltf(motion: Motion, model: Model | None = None) -> bytes:
    """The Motion as a `.gltf`: one JSON text, its buffer embedded as a base64 data URI."""
    gltf, data = document(motion)
    gltf["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode("ascii")
    return json.dumps(gltf, separators=(",", ":")).encode()


def write_glb(motion: Motion, model: Model | None = None) -> bytes:
    """The Motion as a `.glb`: a 12-byte header, the JSON chunk (space-padded), the binary chunk (zero-padded)."""
    gltf, data = document(motion)
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    length = 12 + 8 + len(text) + 8 + len(data)
    return b"".join([struct.pack("<III", GLB_MAGIC, 2, length), struct.pack("<II", len(text), GLB_JSON), text,
                     struct.pack("<II", len(data), GLB_BIN), data])


GLTF = Format(name="gltf", suffix=".gltf", media_type="model/gltf+json", write=write_gltf)
GLB = Format(name="glb", suffix=".glb", media_type="model/gltf-binary", write=write_glb)
