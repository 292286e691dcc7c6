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
reset and time scrubber), recorded by :class:`~rbctrl.viz.recorder.RecorderWindow`: no
server, no port, no process, no network at view time.

The shapes themselves come from :mod:`rbctrl.viz.visuals`, which also enforces the no-leak
rule: mesh triangles are taken from the geometry Pinocchio already loaded, never from a
file (textures are dropped; colours kept: URDF material or the track's colour), and a mesh
whose source file lies outside ``allowed_roots`` (folders, or exact files such as
``rbctrl.urdf_safety.checks.validate_urdf(...).mesh_files``) raises
:class:`~rbctrl.errors.UnsafePathError` before anything is written.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation

from rbctrl.core.io import write_atomic
from rbctrl.errors import ExportError, InvalidInputError
from rbctrl.viz.framing import (
    _camera,
    _down,
    _ground,
    _separate,
    _title,
    legend_entries,
    motion_plane,
)
from rbctrl.viz.recorder import RecorderWindow, host_free_ids
from rbctrl.viz.visuals import Shape, robot_shapes, shape_material

__all__ = ["ExportInfo", "Track", "export_animation", "legend_entries", "render_html"]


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
    model: pin.Model, visual_model: pin.GeometryModel | None, shapes: list[Shape],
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


@host_free_ids()  # no MAC-derived (version-1) ids, no uuidd or socket lookup
def _page(
    model, visual_model, tracks, *, fps, reference_path, title, allowed_roots, max_frames
) -> tuple[str, int, int, float]:
    """The page, its key-frame count, distinct meshes and frame rate used [Hz]."""
    if not tracks:
        raise InvalidInputError("export needs at least one track")
    names = [tr.name for tr in tracks]
    if len(set(names)) != len(names):
        raise InvalidInputError(f"track names must be unique, got {names}", value=names)
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps must be a positive number [Hz], got {fps}", value=fps)
    shapes = robot_shapes(model, visual_model, allowed_roots)
    times, fps = _frame_times(tracks, float(fps), int(max_frames))
    window = RecorderWindow()
    vis = window.scene()
    anim = Animation(default_framerate=fps)
    down = _down(model)
    reach = _reach(model, visual_model, shapes, tracks, times)
    tracks = _separate(tracks, reach)
    first = tracks[0].offset
    focus = [tr for tr in tracks if tr.offset == first]
    if len(focus) == 1 or len(focus) == len(tracks):
        focus = list(tracks)  # several rows of ghosts: frame the first row's motion
    points, seen = [], [np.asarray(tr.offset)[None, :] for tr in tracks]
    moves = None  # the first track's displacements, for the plane of motion
    for track in tracks:
        poses = _placements(model, visual_model, shapes, track, times)
        where = poses[:, :, :3, 3].reshape(-1, 3)
        if moves is None:
            moves = (poses[:, :, :3, 3] - poses[:1, :, :3, 3]).reshape(-1, 3)
        seen.append(where)
        if track in focus:
            points.append(where)
            points.append(np.asarray(track.offset)[None, :])
        for s, shape in enumerate(shapes):
            node = vis["robots"][track.name][shape.name]
            node.set_object(shape.geometry, shape_material(shape, track.color, track.opacity))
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
            seen.append(ref + np.asarray(offset))
            if offset == first:
                points.append(ref + np.asarray(offset))
    shift = _camera(vis, np.vstack(points), down, motion_plane(moves))
    vis["/Grid"].set_transform(shift @ _ground(np.vstack(seen), down))
    vis.set_animation(anim, play=True, repetitions=1)
    n_meshes = len({s.mesh_key for s in shapes if s.mesh_key is not None})
    page = window.to_html(_title(title, model), legend=legend_entries(tracks))
    return page, int(times.size), n_meshes, fps


def _reach(model, visual_model, shapes, tracks, times) -> float:
    """Largest distance [m] of any shape from its robot's base over the motion (≥ 0.1)."""
    stride = max(1, times.size // 20)
    far = 0.1
    for tr in tracks[:3]:
        poses = _placements(model, visual_model, shapes, replace(tr, offset=(0.0, 0.0, 0.0)),
                            times[::stride])  # fmt: skip
        far = max(far, float(np.max(np.linalg.norm(poses[:, :, :3, 3], axis=-1), initial=0.0)))
    return far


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
    return _page(
        model, visual_model, tracks, fps=fps, reference_path=reference_path, title=title,
        allowed_roots=allowed_roots, max_frames=max_frames,
    )[0]  # fmt: skip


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
    page, n_frames, n_meshes, fps_used = _page(
        model, visual_model, tracks, fps=fps, reference_path=reference_path, title=title,
        allowed_roots=allowed_roots, max_frames=max_frames,
    )  # fmt: skip
    text = page.encode("utf-8")
    out = Path(path)
    try:
        write_atomic(out, text)  # turns a failed write into ExportError itself
    except OSError as exc:  # the folder could not be created
        raise ExportError(f"cannot write animation to {str(out)!r}: {exc}", value=str(out)) from exc
    return ExportInfo(out, len(text), n_frames, n_meshes, fps_used)
