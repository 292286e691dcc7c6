"""Serverless meshcat replay of robot motion, written as one self-contained HTML file.

Each :class:`Track` is one robot drawn from the same Pinocchio ``model`` /
``visual_model`` (e.g. the H∞ arm, the PD arm, Monte Carlo plants as translucent ghosts).
Its joint trajectory :math:`q(t)` is resampled on a common grid :math:`t_k = t_0 + k/f`
(:math:`f` the frame rate [Hz]); at every key-frame :math:`k` the placement of geometry
:math:`g` is

.. math:: {}^{0}T_g(t_k) = T_\\text{offset}\\; {}^{0}M_g(q(t_k))\\; T_\\text{shape},

with :math:`{}^{0}M_g` from ``pin.forwardKinematics`` + ``pin.updateGeometryPlacements``
and :math:`T_\\text{shape}` turning three.js's y-axis cylinders onto coal's z-axis. The
key-frames become a meshcat :class:`~meshcat.animation.Animation` (meshcat's play, pause,
reset and time scrubber), recorded by :class:`~rbctrl.recorder.RecorderWindow`: no
server, no port, no process, no network at view time.

Meshes and the no-leak rule: mesh vertices and faces are taken from the geometry Pinocchio
already loaded (coal ``BVHModel`` / ``Convex``), never from a file read by this module,
so textures and DAE ``<init_from>`` images are dropped (colours kept: URDF material or
the track's colour). Before a mesh is used, the real path of its source file must lie in
``allowed_roots`` (folders, or exact files such as
``rbctrl.urdf_checks.validate_urdf(...).mesh_files``); otherwise
:class:`~rbctrl.errors.UnsafePathError` is raised and nothing is written.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import coal
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack
from meshcat.animation import Animation

from rbctrl.errors import ExportError, InvalidInputError, UnsafePathError
from rbctrl.recorder import RecorderWindow

__all__ = ["ExportInfo", "Track", "export_animation", "render_html"]

_ROT_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
_JOINT_SPHERE_RADIUS = 0.015  # [m], drawn at each joint when there is no visual model


@dataclass(frozen=True, eq=False)
class Track:
    """One robot's motion: joint configurations ``q`` (T, nq) [rad] at times ``t`` (T,) [s].

    ``color`` (RGB in [0, 1]) overrides the URDF colours; ``opacity`` in (0, 1] multiplies
    them (ghosts: e.g. 0.25); ``offset`` [m] shifts the whole robot in the world frame.
    """

    name: str
    q: np.ndarray
    t: np.ndarray
    color: tuple[float, float, float] | None = None
    opacity: float = 1.0
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or "/" in self.name:
            raise InvalidInputError(f"track name must be non-empty without '/', got {self.name!r}")
        q = np.array(self.q, dtype=float, ndmin=2)
        t = np.array(self.t, dtype=float).ravel()
        if q.ndim != 2 or q.shape[0] != t.size or t.size == 0:
            raise InvalidInputError(
                f"track {self.name!r}: q must be (T, nq) with T = len(t) = {t.size} >= 1, "
                f"got shape {q.shape}",
                value=q.shape,
            )
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(t))):
            raise InvalidInputError(f"track {self.name!r}: q and t must be finite")
        if np.any(np.diff(t) <= 0):
            raise InvalidInputError(f"track {self.name!r}: t must be strictly increasing")
        opacity = float(self.opacity)
        if not 0.0 < opacity <= 1.0:
            raise InvalidInputError(
                f"track {self.name!r}: opacity must be in (0, 1], got {opacity}", value=opacity
            )
        color = None if self.color is None else tuple(float(c) for c in self.color)
        if color is not None and (len(color) != 3 or not all(0.0 <= c <= 1.0 for c in color)):
            raise InvalidInputError(
                f"track {self.name!r}: color must be 3 numbers in [0, 1], got {self.color}",
                value=self.color,
            )
        offset = tuple(float(v) for v in self.offset)
        if len(offset) != 3 or not np.all(np.isfinite(offset)):
            raise InvalidInputError(f"track {self.name!r}: offset must be 3 finite numbers [m]")
        for key, val in dict(q=q, t=t, opacity=opacity, color=color, offset=offset).items():
            object.__setattr__(self, key, val)
        q.setflags(write=False)
        t.setflags(write=False)


@dataclass(frozen=True)
class ExportInfo:
    """What :func:`export_animation` wrote: file, size [bytes], key-frames, distinct meshes
    embedded (each once, however many tracks share it) and the frame rate used [Hz]."""

    path: Path
    size_bytes: int
    n_frames: int
    n_meshes: int
    fps: float


@dataclass(frozen=True, eq=False)
class _Shape:
    name: str
    geometry: mg.Geometry
    rgba: tuple[float, float, float, float]
    intrinsic: np.ndarray  # T_shape, 4x4
    frame: int  # geometry index in visual_model, or -(joint index) - 1 without visuals
    mesh_key: str | None  # content digest of a mesh's vertices and faces


def _hex(rgb: Sequence[float]) -> int:
    r, g, b = (int(round(255 * min(max(c, 0.0), 1.0))) for c in rgb[:3])
    return (r << 16) | (g << 8) | b


def _check_mesh_file(filename: str, roots: Sequence[Path]) -> None:
    """Raise UnsafePathError unless ``realpath(filename)`` is a root file or lies in a root."""
    real = Path(os.path.realpath(filename))
    for root in roots:
        if real == root or (root.is_dir() and real.is_relative_to(root)):
            return
    raise UnsafePathError(
        f"mesh file {filename!r} (real path {str(real)!r}) is outside the allowed roots "
        f"{[str(r) for r in roots]}; it is not embedded",
        value=filename,
    )


class _IndexedMesh(mg.Geometry):
    """A three.js indexed ``BufferGeometry``: float32 vertices [m], uint16 (when they fit,
    half the bytes) or uint32 triangle indices; normals are computed by the viewer."""

    def __init__(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        super().__init__()
        self.vertices = np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)
        small = self.vertices.shape[0] < 65536
        self.faces = np.ascontiguousarray(faces, dtype=np.uint16 if small else np.uint32)

    def lower(self, object_data: dict) -> dict:
        index_type, code = ("Uint16Array", 0x14) if self.faces.dtype == np.uint16 else (
            "Uint32Array", 0x16
        )  # fmt: skip
        return {
            "uuid": self.uuid,
            "type": "BufferGeometry",
            "data": {
                "attributes": {"position": {
                    "itemSize": 3, "type": "Float32Array", "normalized": False,
                    "array": umsgpack.Ext(0x17, self.vertices.tobytes()),
                }},
                "index": {
                    "itemSize": 1, "type": index_type, "normalized": False,
                    "array": umsgpack.Ext(code, self.faces.tobytes()),
                },
            },
        }  # fmt: skip


def _mesh_geometry(geom: coal.CollisionGeometry) -> _IndexedMesh:
    if isinstance(geom, coal.BVHModelBase):
        faces = [geom.tri_indices(i) for i in range(geom.num_tris)]
    else:  # coal.ConvexBase
        faces = [geom.polygons(i) for i in range(geom.num_polygons)]
    if not faces:
        raise ExportError("a mesh geometry has no triangles to draw")
    tri = np.array([[f[0], f[1], f[2]] for f in faces], dtype=np.int64)
    return _IndexedMesh(np.asarray(geom.vertices(), dtype=np.float64), tri)


def _capsule(radius: float, half_length: float, n_phi: int = 24, n_cap: int = 8):
    """Triangle mesh of a z-axis capsule: a cylinder of half-length ``half_length`` [m]
    capped by two hemispheres of radius ``radius`` [m] (a revolved profile)."""
    a = np.linspace(0.0, 0.5 * np.pi, n_cap + 1)
    top = [(radius * np.cos(x), half_length + radius * np.sin(x)) for x in a[::-1]]
    bottom = [(radius * np.cos(x), -half_length - radius * np.sin(x)) for x in a]
    profile = np.array(top + bottom)  # (rho, z), from the top pole down to the bottom pole
    phi = np.linspace(0.0, 2.0 * np.pi, n_phi, endpoint=False)
    verts = np.stack(
        [np.outer(profile[:, 0], np.cos(phi)), np.outer(profile[:, 0], np.sin(phi)),
         np.repeat(profile[:, 1:], n_phi, axis=1)], axis=-1,
    ).reshape(-1, 3)  # fmt: skip
    i, j = np.meshgrid(np.arange(len(profile) - 1), np.arange(n_phi), indexing="ij")
    a0, a1 = i * n_phi + j, i * n_phi + (j + 1) % n_phi
    b0, b1 = a0 + n_phi, a1 + n_phi
    faces = np.concatenate([np.stack([a0, b0, b1], -1), np.stack([a0, b1, a1], -1)])
    return _IndexedMesh(verts, faces.reshape(-1, 3))


def _primitive(geom: coal.CollisionGeometry) -> tuple[mg.Geometry, np.ndarray]:
    eye = np.eye(4)
    if isinstance(geom, coal.Box):
        return mg.Box(2.0 * np.asarray(geom.halfSide)), eye
    if isinstance(geom, coal.Sphere):
        return mg.Sphere(geom.radius), eye
    if isinstance(geom, coal.Ellipsoid):
        return mg.Ellipsoid(np.asarray(geom.radii)), eye
    if isinstance(geom, coal.Cylinder):
        return mg.Cylinder(2.0 * geom.halfLength, geom.radius), _ROT_Y_TO_Z
    if isinstance(geom, coal.Cone):
        return mg.Cylinder(2.0 * geom.halfLength, radiusTop=0.0, radiusBottom=geom.radius), (
            _ROT_Y_TO_Z
        )
    if isinstance(geom, coal.Capsule):
        return _capsule(geom.radius, geom.halfLength), eye
    raise ExportError(f"cannot draw geometry of type {type(geom).__name__}", value=type(geom))


def _shapes(
    model: pin.Model, visual_model: pin.GeometryModel | None, roots: Sequence[Path]
) -> list[_Shape]:
    if visual_model is None or visual_model.ngeoms == 0:
        ball, grey = mg.Sphere(_JOINT_SPHERE_RADIUS), (0.5, 0.5, 0.5, 1.0)
        return [
            _Shape(f"joint_{j}", ball, grey, np.eye(4), -j - 1, None)
            for j in range(1, model.njoints)
        ]
    shapes, used = [], set()
    for i, obj in enumerate(visual_model.geometryObjects):
        geom = obj.geometry
        key = None
        if isinstance(geom, (coal.BVHModelBase, coal.ConvexBase)):
            _check_mesh_file(obj.meshPath, roots)
            meshcat_geom, intrinsic = _mesh_geometry(geom), np.eye(4)
            digest = hashlib.sha256(meshcat_geom.vertices.tobytes())
            digest.update(meshcat_geom.faces.tobytes())
            key = digest.hexdigest()
        else:
            meshcat_geom, intrinsic = _primitive(geom)
        name = obj.name.replace("/", "_") or f"geom_{i}"
        while name in used:
            name += "_"
        used.add(name)
        rgba = tuple(float(c) for c in obj.meshColor)
        shapes.append(_Shape(name, meshcat_geom, rgba, intrinsic, i, key))
    return shapes


def _frame_times(tracks: Sequence[Track], fps: float, max_frames: int) -> tuple[np.ndarray, float]:
    """Common key-frame times [s] and the frame rate [Hz], lowered to fit ``max_frames``."""
    t0 = min(tr.t[0] for tr in tracks)
    t1 = max(tr.t[-1] for tr in tracks)
    if max_frames < 2:
        raise InvalidInputError(f"max_frames must be >= 2, got {max_frames}", value=max_frames)
    if (t1 - t0) * fps + 1 > max_frames:  # cap the key-frames: lower the frame rate
        fps = (max_frames - 1) / (t1 - t0)
    n = int(np.floor((t1 - t0) * fps + 1e-9)) + 1
    return t0 + np.arange(n) / fps, fps


def _placements(
    model: pin.Model, visual_model: pin.GeometryModel | None, shapes: list[_Shape],
    track: Track, times: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """World placements (n_frames, n_shapes, 4, 4) of every shape of one track."""
    if track.q.shape[1] != model.nq:
        raise InvalidInputError(
            f"track {track.name!r}: q has {track.q.shape[1]} columns, the model has nq = "
            f"{model.nq}",
            value=track.q.shape,
        )
    q = np.column_stack([np.interp(times, track.t, col) for col in track.q.T])
    offset = np.eye(4)
    offset[:3, 3] = track.offset
    data = model.createData()
    gdata = visual_model.createData() if visual_model is not None else None
    out = np.empty((times.size, len(shapes), 4, 4))
    for k, qk in enumerate(q):
        pin.forwardKinematics(model, data, pin.normalize(model, qk))
        if gdata is not None and visual_model.ngeoms:
            pin.updateGeometryPlacements(model, data, visual_model, gdata)
        for s, shape in enumerate(shapes):
            m = gdata.oMg[shape.frame] if shape.frame >= 0 else data.oMi[-shape.frame - 1]
            out[k, s] = offset @ m.homogeneous @ shape.intrinsic
    return out


def _camera(vis, points: np.ndarray) -> None:
    """Aim meshcat's default camera (three.js frame: y up) at the scene from the world -y
    side, a little above and to the right: planar arms moving in the x-z plane face it."""
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    radius = max(float(np.max(np.linalg.norm(points - centre, axis=1))), 0.2)
    distance = 2.2 * radius + float(np.linalg.norm(centre))
    direction = np.array([0.35, 0.45, 1.0]) / np.linalg.norm([0.35, 0.45, 1.0])  # world -y side
    vis["/Cameras/default/rotated/<object>"].set_property("position", list(distance * direction))


def _record(
    model, visual_model, tracks, *, fps, reference_path, allowed_roots, max_frames
) -> tuple[RecorderWindow, int, int, float]:
    if not tracks:
        raise InvalidInputError("export needs at least one track")
    names = [tr.name for tr in tracks]
    if len(set(names)) != len(names):
        raise InvalidInputError(f"track names must be unique, got {names}", value=names)
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps must be a positive number [Hz], got {fps}", value=fps)
    roots = [Path(os.path.realpath(r)) for r in allowed_roots]
    shapes = _shapes(model, visual_model, roots)
    times, fps = _frame_times(tracks, float(fps), int(max_frames))
    window = RecorderWindow()
    vis = window.visualizer()
    anim = Animation(default_framerate=fps)
    points = [np.zeros((1, 3))]
    for track in tracks:
        poses = _placements(model, visual_model, shapes, track, times)
        points.append(poses[:, :, :3, 3].reshape(-1, 3))
        for s, shape in enumerate(shapes):
            rgb = track.color if track.color is not None else shape.rgba[:3]
            alpha = shape.rgba[3] * track.opacity
            extra = {"depthWrite": False} if alpha < 1.0 else {}
            material = mg.MeshPhongMaterial(color=_hex(rgb), opacity=alpha, **extra)
            node = vis["robots"][track.name][shape.name]
            node.set_object(shape.geometry, material)
            node.set_transform(poses[0, s])
            for k in range(times.size):
                anim.at_frame(vis, k)["robots"][track.name][shape.name].set_transform(poses[k, s])
    if reference_path is not None:
        ref = np.array(reference_path, dtype=float, ndmin=2)
        if ref.ndim != 2 or ref.shape[1] != 3 or ref.shape[0] < 2 or not np.isfinite(ref).all():
            raise InvalidInputError(
                f"reference_path must be a finite (P, 3) array with P >= 2 [m], got {ref.shape}",
                value=ref.shape,
            )
        for i, offset in enumerate(dict.fromkeys(tr.offset for tr in tracks)):
            line = mg.Line(
                mg.PointsGeometry((ref + np.asarray(offset)).T.astype(np.float32)),
                mg.LineBasicMaterial(color=0xD62728, linewidth=2.0),
            )
            vis["reference"][f"path_{i}"].set_object(line)
            points.append(ref + np.asarray(offset))
    _camera(vis, np.vstack(points))
    vis.set_animation(anim, play=True, repetitions=1)
    n_meshes = len({s.mesh_key for s in shapes if s.mesh_key is not None})
    return window, int(times.size), n_meshes, fps


def render_html(
    model: pin.Model,
    visual_model: pin.GeometryModel | None,
    tracks: Sequence[Track],
    *,
    fps: float = 30.0,
    reference_path: np.ndarray | None = None,
    title: str | None = None,
    allowed_roots: Sequence[str | os.PathLike[str]] = (),
    max_frames: int = 3600,
) -> str:
    """Return the standalone animation page as a string (arguments as :func:`export_animation`)."""
    window, _, _, _ = _record(
        model, visual_model, tracks, fps=fps, reference_path=reference_path,
        allowed_roots=allowed_roots, max_frames=max_frames,
    )  # fmt: skip
    return window.to_html(title or f"{model.name} animation")


def export_animation(
    model: pin.Model,
    visual_model: pin.GeometryModel | None,
    tracks: Sequence[Track],
    path: str | os.PathLike[str],
    *,
    fps: float = 30.0,
    reference_path: np.ndarray | None = None,
    title: str | None = None,
    allowed_roots: Sequence[str | os.PathLike[str]] = (),
    max_frames: int = 3600,
) -> ExportInfo:
    """Write the tracks' motion as one offline HTML file (atomically: temp file + os.replace).

    Args:
        model: Pinocchio model shared by all tracks.
        visual_model: its visual geometry, or ``None`` (then a sphere marks each joint).
        tracks: robots to replay, resampled on a common grid at ``fps`` [Hz].
        path: output ``.html`` file; its folder is created if needed.
        reference_path: (P, 3) world points [m] drawn as a line (once per track offset).
        title: page title (default: the model's name).
        allowed_roots: folders or exact files mesh source files must lie in (real paths).
        max_frames: refuse more key-frames than this (keeps the file small).

    Raises:
        UnsafePathError: a mesh file lies outside ``allowed_roots``.
        InvalidInputError: bad tracks, fps or reference path.
        ExportError: a geometry cannot be drawn, too many frames, or the file cannot be written.
    """
    window, n_frames, n_meshes, fps_used = _record(
        model, visual_model, tracks, fps=fps, reference_path=reference_path,
        allowed_roots=allowed_roots, max_frames=max_frames,
    )  # fmt: skip
    text = window.to_html(title or f"{model.name} animation").encode("utf-8")
    out = Path(path)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, out)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise ExportError(f"cannot write animation to {str(out)!r}: {exc}", value=str(out)) from exc
    return ExportInfo(out, len(text), n_frames, n_meshes, fps_used)
