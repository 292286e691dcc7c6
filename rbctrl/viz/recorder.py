"""An in-memory meshcat window that records a scene and writes one static HTML page.

:class:`meshcat.Visualizer` only ever talks to its window through ``window.send(command)``
(and, for a few interactive calls, ``open``/``wait``/``get_image``/``get_scene``).
:class:`RecorderWindow` is such a window: it keeps the latest scene state the way
meshcat's own server keeps its scene tree (``set_object`` / ``set_transform`` /
``set_property`` per path, ``delete`` of sub-trees, one ``set_animation``), but it opens no
socket and starts no process. :meth:`RecorderWindow.to_html` then writes a standalone page
(:mod:`rbctrl.viz.page`): meshcat's bundled viewer script inlined, and the recorded
commands embedded as base64 of their msgpack encoding, replayed synchronously on load.

Two size savings over meshcat's own static export:

* every large binary array or long string inside a ``set_object`` (mesh vertices, faces,
  mesh files) is stored once per distinct content and referenced by its SHA-256 digest, so
  several robots sharing a mesh embed it once;
* floats are packed in single precision, and animation key-frames are packed as flat
  ``Float32Array`` ``times``/``values`` arrays (three.js ``KeyframeTrack.parse`` accepts
  both forms) instead of one ``{time, value}`` map per key.

No host identity: meshcat names every object with :func:`uuid.uuid1` (the host's MAC
address and a timestamp; computing it asks ``uuidd`` and reads the interfaces' hardware
addresses). meshcat is imported through :mod:`rbctrl.viz.meshcat_guard` (by
``rbctrl/viz/__init__.py``, before this module), which makes that ``uuid1`` a random
:func:`uuid.uuid4` at import and after; :func:`host_free_ids` states it again for a block, and
:meth:`RecorderWindow.send` replaces every id it records by a content-free one derived
from the order of first appearance (version-4 layout), so exports carry no host identity
and the same scene gives the same page.
"""

from __future__ import annotations

import base64
import contextlib
import hashlib
import json
import re
import types
import uuid
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import meshcat
import meshcat.geometry
import numpy as np
import umsgpack
from meshcat.commands import Delete, SetAnimation, SetObject, SetProperty, SetTransform
from meshcat.path import Path

from rbctrl.errors import ExportError
from rbctrl.viz.page import replay_page

__all__ = ["RecorderWindow", "host_free_ids"]

_BLOB_MIN_LEN = 1024
_BLOB_MARK = "rbctrl-blob:"
_EXT_TYPES = {
    0x12: "Uint8Array",
    0x14: "Uint16Array",
    0x15: "Int32Array",
    0x16: "Uint32Array",
    0x17: "Float32Array",
}


_UUID = re.compile(r"[0-9a-fA-F]{8}-[0-9a-fA-F]{4}-[0-9a-fA-F]{4}-[0-9a-fA-F]{4}-[0-9a-fA-F]{12}")


@contextlib.contextmanager
def host_free_ids() -> Iterator[None]:
    """Within the block, meshcat geometry ids are :func:`uuid.uuid4` (no MAC lookup)."""
    saved = meshcat.geometry.uuid
    meshcat.geometry.uuid = types.SimpleNamespace(uuid1=uuid.uuid4, uuid4=uuid.uuid4)
    try:
        yield
    finally:
        meshcat.geometry.uuid = saved


@dataclass
class _Node:
    object: bytes | None = None
    transform: bytes | None = None
    properties: dict[str, bytes] = field(default_factory=dict)
    children: dict[str, _Node] = field(default_factory=dict)


def _pack(data: dict[str, Any]) -> bytes:
    return umsgpack.packb(data, force_float_precision="single")


def _float32_ext(values: Any) -> umsgpack.Ext:
    return umsgpack.Ext(0x17, np.asarray(values, dtype=np.float32).ravel().tobytes())


class SceneNode:
    """One path of the scene tree, as :class:`meshcat.Visualizer` addresses it: ``node[
    "a/b"]`` is the path below, and each method sends its meshcat command to the window
    (set_object, set_transform, set_property, set_animation, delete)."""

    __slots__ = ("window", "path")

    def __init__(self, window: RecorderWindow, path: Path) -> None:
        self.window, self.path = window, path

    def __getitem__(self, name: str) -> SceneNode:
        return SceneNode(self.window, self.path.append(name))

    def set_object(self, geometry, material=None) -> None:
        self.window.send(SetObject(geometry, material, self.path))

    def set_transform(self, matrix=None) -> None:
        self.window.send(SetTransform(np.eye(4) if matrix is None else matrix, self.path))

    def set_property(self, key: str, value) -> None:
        self.window.send(SetProperty(key, value, self.path))

    def set_animation(self, animation, play: bool = True, repetitions: int = 1) -> None:
        self.window.send(SetAnimation(animation, play=play, repetitions=repetitions))

    def delete(self) -> None:
        self.window.send(Delete(self.path))


class RecorderWindow:
    """A meshcat window that records commands in memory (no server, no port, no process).

    Use it as ``meshcat.Visualizer(window=RecorderWindow())`` or :meth:`visualizer`.
    """

    def __init__(self) -> None:
        self._root = _Node()
        self._animation: bytes | None = None
        self._blobs: dict[str, tuple[str, bytes]] = {}
        self._ids: dict[str, str] = {}

    def visualizer(self) -> meshcat.Visualizer:
        """Return a :class:`meshcat.Visualizer` that draws into this window."""
        return meshcat.Visualizer(window=self)

    def scene(self) -> SceneNode:
        """The root of the scene, drawing into this window without meshcat's live viewer
        (:class:`SceneNode`, the part of :class:`meshcat.Visualizer` an export uses)."""
        return SceneNode(self, Path(("meshcat",)))

    @property
    def n_blobs(self) -> int:
        """Number of distinct large arrays / strings stored once each (meshes, mostly)."""
        return len(self._blobs)

    def _find(self, path: list[str]) -> _Node:
        node = self._root
        for name in path:
            node = node.children.setdefault(name, _Node())
        return node

    def _renamed(self, value: Any) -> Any:
        """``value`` with every UUID string replaced by its order-derived id (module doc)."""
        if isinstance(value, dict):
            return {k: self._renamed(v) for k, v in value.items()}
        if isinstance(value, list):
            return [self._renamed(v) for v in value]
        if isinstance(value, str) and _UUID.fullmatch(value):
            if value not in self._ids:
                seed = hashlib.sha256(f"rbctrl-object-{len(self._ids)}".encode()).digest()
                self._ids[value] = str(uuid.UUID(bytes=seed[:16], version=4))
            return self._ids[value]
        return value

    def _share(self, value: Any) -> Any:
        """Replace large arrays and strings by references to a content-addressed blob."""
        if isinstance(value, dict):
            return {k: self._share(v) for k, v in value.items()}
        if isinstance(value, list):
            return [self._share(v) for v in value]
        if isinstance(value, umsgpack.Ext) and len(value.data) >= _BLOB_MIN_LEN:
            if value.type not in _EXT_TYPES:
                return value
            kind, payload = _EXT_TYPES[value.type], bytes(value.data)
        elif isinstance(value, str) and len(value) >= _BLOB_MIN_LEN:
            kind, payload = "text", value.encode("utf-8")
        else:
            return value
        digest = hashlib.sha256(kind.encode() + b"\0" + payload).hexdigest()[:32]
        self._blobs.setdefault(digest, (kind, payload))
        return _BLOB_MARK + digest

    @staticmethod
    def _compact_animation(animations: list[dict[str, Any]]) -> list[dict[str, Any]]:
        for entry in animations:
            for track in entry["clip"]["tracks"]:
                keys = track.pop("keys")
                track["times"] = _float32_ext([k["time"] for k in keys])
                track["values"] = _float32_ext([k["value"] for k in keys])
        return animations

    def send(self, command: Any) -> None:
        """Record one meshcat command (``SetObject``, ``SetTransform``, ``SetProperty``,
        ``Delete`` or ``SetAnimation``)."""
        data = command.lower()
        kind = data["type"]
        path = [p for p in str(data.get("path", "")).split("/") if p]
        if kind == "set_object":
            data["object"] = self._share(self._renamed(data["object"]))
            node = self._find(path)
            node.object = _pack(data)
            if "<object>" in node.children:
                node.children["<object>"].properties.clear()
        elif kind == "set_transform":
            self._find(path).transform = _pack(data)
        elif kind == "set_property":
            self._find(path).properties[data["property"]] = _pack(data)
        elif kind == "set_animation":
            data["animations"] = self._compact_animation(data["animations"])
            self._animation = _pack(data)
        elif kind == "delete":
            if not path:
                self._root, self._animation = _Node(), None
            else:
                self._find(path[:-1]).children.pop(path[-1], None)
        else:
            raise ExportError(f"a recorded scene cannot replay command type {kind!r}", value=kind)

    def commands(self) -> list[bytes]:
        """Return the msgpack-encoded commands that rebuild the recorded scene, in order:
        depth-first, each node's object, then its properties, then its transform; the
        animation last."""
        out: list[bytes] = []
        stack = [self._root]
        while stack:
            node = stack.pop()
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties.values())
            if node.transform is not None:
                out.append(node.transform)
            stack.extend(reversed(list(node.children.values())))
        if self._animation is not None:
            out.append(self._animation)
        return out

    def blobs(self) -> dict[str, tuple[str, bytes]]:
        """Return the shared blobs: digest -> (JavaScript array type or ``"text"``, bytes)."""
        return dict(self._blobs)

    def to_html(self, title: str = "rbctrl animation", legend=()) -> str:
        """Return one standalone HTML page that shows the recorded scene offline
        (``legend``: (label, CSS colour, opacity) entries, see :func:`replay_page`)."""
        scene = {
            "commands": [base64.b64encode(c).decode("ascii") for c in self.commands()],
            "blobs": {
                k: [kind, base64.b64encode(b).decode("ascii")]
                for k, (kind, b) in self._blobs.items()
            },
        }
        scene_json = json.dumps(scene, separators=(",", ":")).replace("</", "<\\/")
        return replay_page(title, scene_json, _BLOB_MARK, legend=legend)

    # The rest of meshcat's window interface, for a Visualizer bound to this window.
    def get_scene(self) -> str:
        """Return :meth:`to_html` (what ``Visualizer.static_html()`` asks for)."""
        return self.to_html()

    def close(self) -> None:
        """Nothing to close: the recorder holds no resource."""

    def open(self) -> RecorderWindow:
        raise ExportError("a RecorderWindow has no server to open; write to_html() instead")

    def wait(self) -> str:
        raise ExportError("a RecorderWindow has no browser to wait for")

    def get_image(self) -> Any:
        raise ExportError("a RecorderWindow cannot capture images; it renders nothing")
