"""Pinocchio reads only what :func:`~rbctrl.urdf_safety.checks.validate_urdf` checked.

* :func:`build_model` parses validated URDF bytes with urdfdom while capturing what it
  prints on file descriptor 2: an accepted file never shows a urdfdom line, and a urdfdom
  ``Error`` (an element it could not read and would drop) becomes one
  :class:`~rbctrl.errors.UrdfXmlError` instead of a silently smaller model.
* :func:`build_visual_model` builds the visual geometry from the same bytes and from the
  mesh bytes checked at validation (:mod:`rbctrl.urdf_safety.meshes`): each mesh is
  written to a private temporary folder and the URDF's ``filename`` attributes point there,
  so the loader never opens the URDF path or a mesh path again (no time-of-check /
  time-of-use swap) and finds no other file beside the mesh. ``<texture>`` elements are
  dropped. Each ``GeometryObject.meshPath`` is set back to the mesh's real path.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

import defusedxml.ElementTree as DET
import pinocchio as pin

from rbctrl.errors import UrdfXmlError
from rbctrl.urdf_safety.report import UrdfReport

__all__ = ["build_model", "build_visual_model", "captured_stderr"]


@contextlib.contextmanager
def captured_stderr() -> Iterator[list[str]]:
    """Redirect file descriptor 2 (C++ prints included) into a list of lines, filled on exit."""
    lines: list[str] = []
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text = sink.read().decode("utf-8", "replace")
            lines.extend(s.strip() for s in text.splitlines() if s.strip())


def _urdfdom_error(lines: list[str], where: str) -> UrdfXmlError:
    first = next((s for s in lines if "Error" in s), lines[0] if lines else "no message")
    return UrdfXmlError(f"URDF {where!r}: urdfdom cannot read it: {first[:160]}", element=where)


def build_model(raw: bytes, where: str = "<bytes>") -> pin.Model:
    """Pinocchio model of validated URDF bytes; urdfdom's prints captured (module doc).

    Raises:
        UrdfXmlError: urdfdom refused the file or reported an error while reading it.
    """
    with captured_stderr() as lines:
        try:
            model = pin.buildModelFromXML(raw.decode("utf-8"))
        except (ValueError, RuntimeError) as exc:
            model = exc
    if isinstance(model, Exception) or any("Error" in s for s in lines):
        raise _urdfdom_error(lines, where) from (model if isinstance(model, Exception) else None)
    return model


def build_visual_model(full: pin.Model, raw: bytes, report: UrdfReport) -> pin.GeometryModel:
    """Visual geometry of ``full`` from the validated bytes and checked meshes (module doc).

    Args:
        full: the model :func:`build_model` returned for ``raw``.
        raw: the validated URDF bytes (SHA-256 ``report.sha256``).
        report: the validation report, whose ``meshes`` hold the checked mesh bytes.

    Raises:
        UrdfXmlError: the geometry cannot be read from the checked data.
    """
    root = DET.fromstring(raw, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    with tempfile.TemporaryDirectory(prefix="rbctrl-meshes-") as tmp:
        real_of: dict[str, Path] = {}
        written: dict[str, str] = {}
        for link in root.findall("link"):
            for tag in ("visual", "collision"):
                for shape in link.findall(tag):
                    for tex in shape.findall("material/texture"):
                        shape.find("material").remove(tex)
                    mesh = shape.find("geometry/mesh")
                    if mesh is not None and mesh.get("filename") not in report.meshes:
                        link.remove(shape)  # not checked (missing or refused): not drawn
                        continue
                    for mesh in shape.findall("geometry/mesh"):
                        checked = report.meshes[mesh.get("filename")]
                        key = str(checked.path)
                        if key not in written:
                            name = os.path.join(tmp, f"mesh{len(written)}{checked.suffix}")
                            with open(name, "wb") as fh:
                                fh.write(checked.data)
                            written[key] = name
                            real_of[name] = checked.path
                        mesh.set("filename", written[key])
        for mat in root.findall("material"):
            for tex in mat.findall("texture"):
                mat.remove(tex)
        xml = ET.tostring(root, encoding="unicode")
        where = str(report.path)
        with captured_stderr() as lines:
            try:
                geom = pin.buildGeomFromUrdfString(
                    full, xml, pin.GeometryType.VISUAL, package_dirs=[tmp]
                )
            except (ValueError, RuntimeError) as exc:
                geom = exc
        if isinstance(geom, Exception):
            raise _urdfdom_error(lines or [str(geom)], where) from geom
    for obj in geom.geometryObjects:
        if obj.meshPath in real_of:
            obj.meshPath = str(real_of[obj.meshPath])
    return geom
