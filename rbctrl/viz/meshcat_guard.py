"""meshcat without the host's identity: no MAC address lookup, at import or later.

meshcat names every scene element with :func:`uuid.uuid1`, and one call runs when
``meshcat.geometry`` is imported (the default ``material=MeshPhongMaterial()`` argument of
``Mesh.__init__`` is evaluated then). CPython's ``uuid1`` asks libuuid, which connects to
``uuidd`` and reads each network interface's hardware address (``ioctl(SIOCGIFHWADDR)``),
or :func:`uuid.getnode`, which does the same in Python. :func:`import_meshcat` imports
meshcat with ``uuid.uuid1`` replaced by :func:`uuid.uuid4` for the duration of the import,
then binds ``meshcat.geometry.uuid`` for good to a namespace whose ``uuid1`` is ``uuid4``.

``rbctrl/viz/__init__.py`` calls it, so every module of :mod:`rbctrl.viz` (the only one that
imports meshcat) finds meshcat already guarded. The recorder renames every id again
(:mod:`rbctrl.viz.recorder`), so pages do not depend on these random ids.

meshcat's package ``__init__`` imports its live viewer (``meshcat.visualizer``: zmq,
tornado, IPython, PIL; ~0.3 s), which an offline export never uses. When meshcat is not
loaded yet, :func:`import_meshcat` registers the package without running its ``__init__``
(:class:`_LazyPackage`) and imports only the modules rbctrl uses (geometry, commands,
path, animation, transformations); the first attribute asked of the package that these do
not provide (``meshcat.Visualizer``, ``meshcat.servers``, ...) runs the real ``__init__``
in place, so other code in the same process sees the whole package.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types
import uuid

__all__ = ["import_meshcat"]


def _uuid4_for_uuid1(node: int | None = None, clock_seq: int | None = None) -> uuid.UUID:
    return uuid.uuid4()


#: The meshcat modules an offline export uses (none imports the live viewer).
PARTS = ("meshcat.geometry", "meshcat.commands", "meshcat.path", "meshcat.animation")


class _LazyPackage(types.ModuleType):
    """The ``meshcat`` package before its ``__init__`` ran: a submodule it lacks is imported;
    the first other attribute it lacks runs that ``__init__`` in this module (once), then
    is looked up again."""

    def __getattr__(self, name: str):
        if name.startswith("__") or self.__dict__.get("_rbctrl_initialised"):
            raise AttributeError(f"module 'meshcat' has no attribute {name!r}")
        if importlib.util.find_spec(f"meshcat.{name}") is not None:
            return importlib.import_module(f"meshcat.{name}")
        self.__dict__["_rbctrl_initialised"] = True
        self.__spec__.loader.exec_module(self)
        return getattr(self, name)


def _register_package() -> None:
    """Put meshcat's package in ``sys.modules`` with its ``__init__`` deferred (module doc)."""
    spec = importlib.util.find_spec("meshcat")
    if spec is None or spec.loader is None or spec.submodule_search_locations is None:
        importlib.import_module("meshcat")  # not a regular package: its own error or import
        return
    package = importlib.util.module_from_spec(spec)
    package.__class__ = _LazyPackage
    sys.modules["meshcat"] = package


def import_meshcat() -> types.ModuleType:
    """Import ``meshcat.geometry`` with no MAC lookup and keep its ids host-free (module doc);
    without loading meshcat's live viewer when meshcat is not loaded yet.

    Returns:
        The ``meshcat.geometry`` module, whose ``uuid.uuid1`` is :func:`uuid.uuid4`.
    """
    geometry = sys.modules.get("meshcat.geometry")
    if geometry is None:
        saved = uuid.uuid1
        uuid.uuid1 = _uuid4_for_uuid1
        try:
            if "meshcat" not in sys.modules:
                _register_package()
            for part in PARTS:
                importlib.import_module(part)
            geometry = sys.modules["meshcat.geometry"]
        finally:
            uuid.uuid1 = saved
    if getattr(geometry.uuid, "uuid1", None) is not uuid.uuid4:
        geometry.uuid = types.SimpleNamespace(uuid1=uuid.uuid4, uuid4=uuid.uuid4)
    return geometry
