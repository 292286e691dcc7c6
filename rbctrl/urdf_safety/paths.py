"""Confinement of the files an untrusted URDF points at.

Two jobs, both done without trusting the file system layout the URDF suggests:

* :func:`read_untrusted_file` reads the URDF itself: it must be a regular file (FIFOs,
  devices and directories are refused after ``os.stat`` and before any blocking
  ``open``) of at most :data:`MAX_URDF_BYTES`.
* :func:`resolve_mesh_path` maps a ``<mesh filename="...">`` to an absolute real path that
  stays inside the robot's own package.

Path rules of :func:`resolve_mesh_path`:

* ``package://NAME/rest`` is looked up as ``P/NAME/rest`` for each package dir ``P`` in
  order (a package dir *contains* package folders, like ``.../share`` contains
  ``example-robot-data/``). After ``os.path.realpath`` the file must stay inside
  ``realpath(P/NAME)``; the first candidate that is an existing regular file wins.
* a relative path is resolved against the URDF's folder; after ``realpath`` it must stay
  inside the URDF's folder or inside the package folder ``P/NAME`` that holds the URDF, for
  a package dir ``P`` containing the URDF (so ``../meshes/x.stl`` beside ``urdf/`` works
  when the package dir is given).
* absolute paths, ``file://``, any other URI scheme and escapes (``..``, symlinks pointing
  outside) raise :class:`~rbctrl.errors.UnsafePathError`.
* a confined path whose file does not exist, or is not a regular file, raises
  :class:`~rbctrl.errors.UrdfFileError` naming the path: a URDF whose meshes are missing
  cannot be rendered, and a FIFO posing as a mesh would hang a mesh loader.

``ROS_PACKAGE_PATH`` and every other environment variable are never consulted.
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Iterable, Sequence
from pathlib import Path

from rbctrl.errors import UnsafePathError, UrdfFileError

__all__ = [
    "LFS_POINTER_PREFIX",
    "MAX_URDF_BYTES",
    "infer_package_dirs",
    "mesh_problem",
    "package_name",
    "read_untrusted_file",
    "resolve_link_meshes",
    "resolve_mesh_path",
]

#: Largest URDF accepted [bytes]. The biggest example-robot-data URDF is ~0.5 MB.
MAX_URDF_BYTES = 10 * 1024 * 1024

#: First bytes of a Git LFS pointer file (a clone without ``git lfs pull``), per the LFS spec.
LFS_POINTER_PREFIX = b"version https://git-lfs.github.com/spec/"

_PACKAGE = "package://"
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")


def read_untrusted_file(
    path: str | os.PathLike[str], max_bytes: int = MAX_URDF_BYTES, what: str = "URDF"
) -> bytes:
    """Read a regular file of at most ``max_bytes`` [bytes] without ever blocking.

    ``os.stat`` + ``stat.S_ISREG`` refuse FIFOs, sockets, devices and directories before the
    file is opened; the open uses ``O_NONBLOCK`` and the type and size are checked again
    on the open descriptor (``fstat``), so a file swapped for a FIFO in between is refused.

    Args:
        path: the file. max_bytes: size cap [bytes]. what: how errors name the file.

    Raises:
        UrdfFileError: missing, not a regular file, unreadable or larger than ``max_bytes``.
    """
    name = os.fspath(path)
    try:
        st = os.stat(name)
    except (OSError, ValueError) as exc:
        raise UrdfFileError(f"{what} {name!r}: cannot stat ({exc})", element=name) from exc
    _require_regular(name, st.st_mode, what)
    _require_size(name, st.st_size, max_bytes, what)
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise UrdfFileError(f"{what} {name!r}: cannot open ({exc})", element=name) from exc
    try:
        st = os.fstat(fd)
        _require_regular(name, st.st_mode, what)
        _require_size(name, st.st_size, max_bytes, what)
        chunks, total = [], 0
        while total <= max_bytes:
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise UrdfFileError(f"{what} {name!r}: cannot read ({exc})", element=name) from exc
    finally:
        os.close(fd)
    _require_size(name, total, max_bytes, what)
    return b"".join(chunks)


def resolve_mesh_path(filename: str, urdf_dir: Path, package_dirs: Sequence[Path]) -> Path:
    """Absolute real path of a mesh, confined to the robot's package (rules in module doc).

    Args:
        filename: the ``filename`` attribute of a ``<mesh>`` element.
        urdf_dir: folder of the URDF file (relative paths are resolved against it).
        package_dirs: folders that contain package folders, searched in order for
            ``package://`` URIs. An empty sequence resolves no ``package://`` URI.

    Returns:
        The real path (symlinks resolved) of an existing regular file.

    Raises:
        UnsafePathError: absolute path, ``file://`` or other scheme, or an escape.
        UrdfFileError: the confined file does not exist or is not a regular file.
    """
    if not isinstance(filename, str) or not filename.strip() or "\x00" in filename:
        raise UnsafePathError(f"mesh filename {filename!r} is empty or invalid", value=filename)
    base = Path(os.path.realpath(urdf_dir))
    if isinstance(package_dirs, (str, bytes, os.PathLike)):  # one dir, not its characters
        package_dirs = [package_dirs]
    dirs = [Path(os.path.realpath(p)) for p in package_dirs]
    if filename.startswith(_PACKAGE):
        return _resolve_package(filename, dirs)
    if _SCHEME.match(filename) or filename.startswith("//"):
        raise UnsafePathError(
            f"mesh filename {filename!r}: only package:// URIs and relative paths are allowed",
            value=filename,
        )
    if os.path.isabs(filename) or filename.startswith(("\\", "~")):  # "~" as in a shell
        raise UnsafePathError(f"mesh filename {filename!r}: absolute path refused", value=filename)
    roots = [base] + [pkg for pkg in (_package_holding(base, p) for p in dirs) if pkg]
    candidate = Path(os.path.realpath(base / filename))
    if not any(_inside(candidate, root) for root in roots):
        raise UnsafePathError(
            f"mesh filename {filename!r} resolves to {str(candidate)!r}, outside the robot's "
            f"package {[str(r) for r in roots]}",
            value=filename,
        )
    _require_mesh_file(filename, candidate)
    return candidate


def mesh_problem(path: Path) -> str | None:
    """Why the confined file ``path`` cannot be a mesh (``"is empty"``, …), or None.

    Reads at most 64 bytes (``O_NONBLOCK``): an empty file, or a Git LFS pointer (a small
    text file starting with :data:`LFS_POINTER_PREFIX` in place of the mesh), is named.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return "is not a regular file"
            head = os.read(fd, 64)
        finally:
            os.close(fd)
    except OSError as exc:
        return f"is unreadable ({exc.strerror or exc})"
    if not head:
        return "is empty"
    if head.startswith(LFS_POINTER_PREFIX):
        return "is a Git LFS pointer file, not the mesh (fetch it with 'git lfs pull')"
    return None


def resolve_link_meshes(
    filenames: Sequence[str], urdf_dir: Path, dirs: Sequence[Path], defer: bool
) -> tuple[tuple[Path, ...], tuple[tuple[str, str], ...]]:
    """The confined real paths of a link's meshes (no duplicates, in order), and, with
    ``defer``, ``(filename, reason)`` of those that are missing or unusable
    (:func:`mesh_problem`) instead of raising. Unsafe paths raise either way.
    """
    files: dict[Path, None] = {}
    missing: dict[str, str] = {}
    for filename in filenames:
        try:
            found = resolve_mesh_path(filename, urdf_dir, dirs)
        except UnsafePathError:
            raise
        except UrdfFileError as exc:
            if not defer:
                raise
            missing[filename] = str(exc)
            continue
        why = mesh_problem(found) if defer else None
        if why is None:
            files[found] = None
        else:
            missing[filename] = f"mesh filename {filename!r}: {str(found)!r} {why}"
    return tuple(files), tuple(missing.items())


def infer_package_dirs(urdf_dir: Path, package_names: Iterable[str]) -> tuple[Path, ...]:
    """Package dirs implied by the URDF's own location, for ``package_dirs=None``.

    For each ``package://NAME`` the URDF uses, the parent of the nearest ancestor-or-self
    folder of ``realpath(urdf_dir)`` named ``NAME`` is a package dir: the URDF lives inside
    package ``NAME``, so its files may come from there and from nowhere else. Names with no
    such ancestor add nothing (their meshes then fail to resolve).
    """
    base = Path(os.path.realpath(urdf_dir))
    found: list[Path] = []
    for name in package_names:
        for folder in (base, *base.parents):
            if folder.name == name and folder.parent not in found:
                found.append(folder.parent)
                break
    return tuple(found)


def package_name(filename: str) -> str | None:
    """``NAME`` of a ``package://NAME/rest`` URI, else None."""
    if not filename.startswith(_PACKAGE):
        return None
    return filename[len(_PACKAGE) :].split("/", 1)[0]


def _resolve_package(filename: str, dirs: Sequence[Path]) -> Path:
    name, _, rest = filename[len(_PACKAGE) :].partition("/")
    if name in ("", ".", "..") or "\\" in name or not rest.strip("/"):
        raise UnsafePathError(
            f"mesh filename {filename!r}: package name {name!r} or path {rest!r} is invalid",
            value=filename,
        )
    if rest.startswith("/"):
        raise UnsafePathError(f"mesh filename {filename!r}: absolute path refused", value=filename)
    for pkg_dir in dirs:
        root = Path(os.path.realpath(pkg_dir / name))
        candidate = Path(os.path.realpath(pkg_dir / name / rest))
        if not _inside(candidate, root):
            raise UnsafePathError(
                f"mesh filename {filename!r} resolves to {str(candidate)!r}, outside its "
                f"package {str(root)!r}",
                value=filename,
            )
        if os.path.lexists(candidate):
            _require_mesh_file(filename, candidate)
            return candidate
    raise UrdfFileError(
        f"mesh filename {filename!r}: not found in package dirs {[str(d) for d in dirs]}",
        element=filename,
        value=[str(d) for d in dirs],
    )


def _package_holding(base: Path, pkg_dir: Path) -> Path | None:
    """Package folder ``pkg_dir/NAME`` that contains ``base``, if any."""
    if base == pkg_dir or not _inside(base, pkg_dir):
        return None
    return pkg_dir / base.relative_to(pkg_dir).parts[0]


def _inside(path: Path, root: Path) -> bool:
    return path == root or root in path.parents


def _require_mesh_file(filename: str, path: Path) -> None:
    try:
        st = os.stat(path)
    except OSError as exc:
        raise UrdfFileError(
            f"mesh filename {filename!r}: file {str(path)!r} does not exist", element=filename
        ) from exc
    _require_regular(str(path), st.st_mode, f"mesh {filename!r}")


def _require_regular(name: str, mode: int, what: str) -> None:
    if not stat.S_ISREG(mode):
        kind = "a directory" if stat.S_ISDIR(mode) else "not a regular file (FIFO/device?)"
        raise UrdfFileError(f"{what}: {name!r} is {kind}", element=name)


def _require_size(name: str, size: int, max_bytes: int, what: str = "URDF") -> None:
    if size > max_bytes:
        raise UrdfFileError(
            f"{what} {name!r}: {size} bytes exceeds the limit of {max_bytes} bytes",
            element=name,
            value=size,
        )
