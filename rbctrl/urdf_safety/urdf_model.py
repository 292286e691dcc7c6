"""yourdfpy's model of a URDF whose bytes rbctrl has already validated.

:func:`rbctrl.urdf_safety.checks.validate_urdf` checks the raw bytes (size caps, strict XML
without DTD or entities, every number and path); only then are the same bytes handed to
yourdfpy, from memory, with its scene graph and mesh loading off and a filename handler
that refuses every call, so yourdfpy never opens a path or a mesh by itself.
"""

from __future__ import annotations

import io
import logging

import defusedxml.ElementTree as DET
import yourdfpy

from rbctrl.errors import UnsafePathError, UrdfXmlError

__all__ = ["parse_urdf_model", "urdf_model_bytes"]


def _refuse(filename: str) -> str:
    raise UnsafePathError(
        f"yourdfpy asked to open {filename!r}; rbctrl resolves mesh paths itself",
        value=filename,
    )


def parse_urdf_model(raw: bytes) -> yourdfpy.URDF:
    """The yourdfpy model of validated URDF bytes (nothing read from disk).

    Args:
        raw: The URDF bytes that passed :func:`rbctrl.urdf_safety.checks.validate_urdf`.

    Raises:
        UrdfXmlError: The bytes are not strict XML without DTD (checked again here, so
            yourdfpy's lenient fallback parser is never reached).
    """
    try:
        DET.fromstring(raw, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except Exception as exc:  # ParseError or a defusedxml refusal
        raise UrdfXmlError(f"URDF bytes are not strict XML: {exc}", value=len(raw)) from exc
    log = logging.getLogger("yourdfpy")
    level = log.level
    log.setLevel(logging.CRITICAL)  # its parse-failure fallback logs; the check above
    try:  # guarantees it is not taken
        return yourdfpy.URDF.load(
            io.BytesIO(raw),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
            filename_handler=_refuse,
        )
    finally:
        log.setLevel(level)


def _verbatim(filename: str) -> str:
    return filename


def urdf_model_bytes(model: yourdfpy.URDF) -> bytes:
    """The model serialised by yourdfpy, mesh filenames written as they were read.

    Numbers are written with Python's ``str`` (shortest round-trip form), so floats survive
    a write and a read exactly. Elements yourdfpy does not model (``<gazebo>``, unknown
    tags) are not written.
    """
    writer = yourdfpy.URDF(
        robot=model.robot,
        build_scene_graph=False,
        build_collision_scene_graph=False,
        load_meshes=False,
        load_collision_meshes=False,
        filename_handler=_verbatim,
    )
    return writer.write_xml_string()
