"""MJCF input: a MuJoCo ``arm.xml`` through Pinocchio's MJCF parser, with rbctrl's checks.

The file is untrusted input. Before Pinocchio sees it, the bytes are read through
:func:`rbctrl.urdf_safety.paths.read_untrusted_file` (regular file, size cap) and parsed by
defusedxml (no DTD, no entities, at most :data:`MAX_ELEMENTS` elements, root ``<mujoco>``);
every ``<include file>`` is checked the same way and must, like every ``<mesh file>``, lie
inside the file's folder or a package dir (the arm is drawn with one sphere per joint). Pinocchio
(``pinocchio.buildModelFromMJCF``) then builds the model, which gets the checks a URDF gets:
finite masses and physically realisable inertias of the moving bodies
(:func:`rbctrl.urdf_safety.values.check_inertia`), ordered joint limits, a single serial
chain after the locks (:func:`rbctrl.model.chain.reduce_to_chain`; joints named in an
``<equality>`` constraint are locked by default, like URDF ``<mimic>`` joints).
Two things Pinocchio's parser gets wrong are done by rbctrl first: the default classes'
joint attributes (:mod:`rbctrl.model.mjcf_classes`) and the mass of a body whose mass comes
from mesh geoms (:mod:`rbctrl.model.mjcf_inertia`; the meshes are then read, checked).

What MuJoCo models and rbctrl does not is stated in one warning line each: tendons,
equality constraints, actuators (rbctrl commands joint torques; gears, gains and
``forcerange`` are not read), contacts.
"""

from __future__ import annotations

import os
import tempfile
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
import numpy as np
import pinocchio as pin

from rbctrl.errors import ModelError, UnsafePathError, UrdfValueError, UrdfXmlError
from rbctrl.model.chain import reduce_to_chain
from rbctrl.model.inertials import LinkParameters
from rbctrl.model.loader import LoadedUrdf, RobotLoadWarning
from rbctrl.model.mjcf_classes import resolve_joint_defaults
from rbctrl.model.mjcf_inertia import add_geom_inertials
from rbctrl.urdf_safety.geometry import captured_stderr
from rbctrl.urdf_safety.paths import read_untrusted_file
from rbctrl.urdf_safety.values import check_inertia

__all__ = ["MAX_ELEMENTS", "UNSUPPORTED", "is_mjcf", "load_mjcf"]

#: Largest number of XML elements in an MJCF file (with its includes).
MAX_ELEMENTS = 100_000
#: MJCF sections rbctrl does not model → what that means for the user.
UNSUPPORTED = {
    "tendon": "tendons are ignored (their forces do not act on the joints)",
    "equality": "equality constraints are ignored (their joints are locked by default)",
    "actuator": "actuators are ignored: rbctrl commands joint torques (gears, gains and "
    "force ranges are not read)",
    "contact": "contact pairs and exclusions are ignored (no contact is simulated)",
}


def is_mjcf(path: str | os.PathLike[str]) -> bool:
    """True for a ``*.xml`` file whose root element is ``<mujoco>`` (read at most 4 KiB)."""
    p = Path(path)
    if p.suffix.lower() != ".xml" or not p.is_file():
        return False
    with open(p, "rb") as fh:
        head = fh.read(4096)
    return b"<mujoco" in head


def _inside(path: Path, root: Path) -> bool:
    return path == root or root in path.parents


def _tree(path: Path, roots: Sequence[Path], seen: list[Path]):
    """The checked XML tree of ``path`` with every ``<include>`` replaced by the children of
    the included file's root (MuJoCo's semantics), each file checked (module docstring)."""
    real = Path(os.path.realpath(path))
    if not any(_inside(real, r) for r in roots):
        raise UnsafePathError(f"MJCF include {str(path)!r} is outside the package dirs "
                              f"{[str(r) for r in roots]}", value=str(path))  # fmt: skip
    if real in seen:
        raise UrdfXmlError(f"MJCF {str(real)!r} includes itself", value=str(real))
    seen.append(real)
    data = read_untrusted_file(real)
    try:
        root = DET.fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except (defusedxml.DefusedXmlException, DET.ParseError) as exc:
        raise UrdfXmlError(f"MJCF {str(real)!r}: {exc}", value=str(real)) from None
    for parent in list(root.iter()):
        for i, child in reversed(list(enumerate(list(parent)))):
            if child.tag == "include":
                sub = _tree(real.parent / child.get("file", ""), roots, seen)
                parent[i : i + 1] = list(sub)
    if sum(1 for _ in root.iter()) > MAX_ELEMENTS:
        raise UrdfXmlError(f"MJCF {str(real)!r} has more than {MAX_ELEMENTS} elements")
    return root


def _merge_defaults(root) -> None:
    """Move the classes of every further top-level ``<default>`` into the first one:
    Pinocchio's parser reads only the first (a class defined in another is unknown to it)."""
    tops = [e for e in list(root) if e.tag == "default"]
    for extra in tops[1:]:
        tops[0].extend(list(extra))
        root.remove(extra)


def _check_meshes(path: Path, elems: list, roots: Sequence[Path]) -> None:
    compiler = [e for e in elems if e.tag == "compiler"]
    meshdir = next((c.get("meshdir") or c.get("assetdir") for c in compiler
                    if c.get("meshdir") or c.get("assetdir")), "")  # fmt: skip
    for mesh in [e for e in elems if e.tag in ("mesh", "hfield", "texture", "skin")]:
        name = mesh.get("file")
        if not name:
            continue
        if "://" in name or os.path.isabs(name) or os.path.isabs(meshdir):
            raise UnsafePathError(f"MJCF asset file {name!r}: absolute path refused", value=name)
        real = Path(os.path.realpath(path.parent / meshdir / name))
        if not any(_inside(real, r) for r in roots):
            raise UnsafePathError(f"MJCF asset file {name!r} resolves outside the package "
                                  f"dirs {[str(r) for r in roots]}", value=name)  # fmt: skip


def _check_model(model: pin.Model) -> None:
    for j in range(1, model.njoints):
        body = model.inertias[j]
        J = np.asarray(body.inertia)
        six = (J[0, 0], J[0, 1], J[0, 2], J[1, 1], J[1, 2], J[2, 2])
        try:
            check_inertia(f"body of joint {model.names[j]!r}", float(body.mass), six)
        except UrdfValueError as exc:
            msg = f"MJCF {exc.message}: fix its <inertial> or lock {model.names[j]!r}"
            raise UrdfValueError(msg, element=model.names[j]) from None
    lo, hi = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    bad = np.flatnonzero(np.isnan(lo) | np.isnan(hi) | (lo > hi))
    if bad.size:
        raise UrdfValueError(f"MJCF joint limits [{lo[bad[0]]}, {hi[bad[0]]}] are not ordered",
                             value=float(lo[bad[0]]))  # fmt: skip


def _rename_repeated_frames(model: pin.Model, joints: set[str]) -> set[str]:
    """Each of ``joints`` named like a body (MJCF's joint "gripper" in body "gripper")
    becomes ``<name>_joint``, joint and frame, so that Pinocchio can lock it (in place);
    returns the names renamed."""
    names, renamed = [f.name for f in model.frames], set()
    for i, frame in enumerate(model.frames):
        if (names.count(frame.name) > 1 and frame.type == pin.FrameType.JOINT
                and frame.name in joints):  # fmt: skip
            new = frame.name + "_joint"
            while new in names:
                new += "_"
            j = list(model.names).index(frame.name)
            renamed.add(frame.name)
            model.names[j] = new
            names[i] = frame.name = new
            model.frames[i] = frame
    return renamed


def load_mjcf(
    path: str | os.PathLike[str],
    *,
    package_dirs: Sequence[str | os.PathLike[str]] | None = None,
    locked_joints: Sequence[str] | None = None,
    tip: str | None = None,
) -> LoadedUrdf:
    """Validate an MJCF file, build it with Pinocchio and reduce it to the chain to ``tip``.

    Arguments as in :meth:`rbctrl.model.robot.Robot.from_urdf`. The result has no visual
    geometry (meshes are not read) and one :class:`LinkParameters` per moving body.

    Raises:
        UrdfError: The file or an include fails the checks, or Pinocchio cannot parse it.
        ModelError: A floating or multi-DoF joint, a branching tree without ``tip``.
    """
    path = Path(path).expanduser().absolute()
    roots = [Path(os.path.realpath(path.parent))]
    roots += [Path(os.path.realpath(p)) for p in (package_dirs or ())]
    tree = _tree(path, roots, [])
    if tree.tag != "mujoco":
        raise UrdfXmlError(f"root element is <{tree.tag}>, expected <mujoco>")
    _merge_defaults(tree)
    elems = list(tree.iter())
    _check_meshes(path, elems, roots)
    for tag, text in UNSUPPORTED.items():
        n = sum(len(list(e)) for e in elems if e.tag == tag)
        if n:
            warnings.warn(f"MJCF <{tag}> ({n} element(s)): {text}", RobotLoadWarning, 3)
    resolve_joint_defaults(tree)  # Pinocchio drops a default class's joint pos
    add_geom_inertials(tree, path, roots)  # Pinocchio puts 1 kg for a mesh's mass
    if any(e.tag == "freejoint" or (e.tag == "joint" and e.get("type") == "free")
           for e in elems):  # fmt: skip
        raise ModelError("MJCF has a free joint: floating bases are not supported (rbctrl "
                         "controls fixed-base serial arms)", value=str(path))  # fmt: skip
    # Pinocchio parses exactly the checked tree (includes inlined), from a private folder.
    with tempfile.TemporaryDirectory(prefix="rbctrl-mjcf-") as tmp:
        checked = Path(tmp) / path.name
        checked.write_bytes(ET.tostring(tree, encoding="utf-8"))
        try:
            with captured_stderr():
                full = pin.buildModelFromMJCF(str(checked))
        except (RuntimeError, ValueError, IndexError, KeyError) as exc:
            raise UrdfXmlError(f"Pinocchio cannot read the MJCF {str(path)!r}: {exc} (a name "
                               "its parser does not know)", value=str(path)) from None  # fmt: skip
    _check_model(full)
    coupled = {e.get(k) for e in elems if e.tag == "joint" and e.get("joint1")
               for k in ("joint1", "joint2") if e.get(k)}  # fmt: skip
    renamed: dict[str, str] = {}  # joint renamed in the model -> its name in the file
    try:
        model, tip_name = reduce_to_chain(
            full, locked_joints=locked_joints, tip=tip, coupled=coupled
        )
    except ModelError as exc:  # a locked joint named like a body: Pinocchio cannot lock it
        if "Several frames match" not in exc.message:
            raise
        locked = _rename_repeated_frames(full, {full.names[j] for j in exc.context["value"]})
        renamed = {f"{n}_joint": n for n in locked}
        coupled = {f"{n}_joint" if n in locked else n for n in coupled}
        if locked_joints is not None:
            locked_joints = [f"{n}_joint" if n in locked else n for n in locked_joints]
        model, tip_name = reduce_to_chain(
            full, locked_joints=locked_joints, tip=tip, coupled=coupled
        )
    links = []
    for j in range(1, model.njoints):
        body = next(f.name for f in model.frames
                    if f.parentJoint == j and f.type == pin.FrameType.BODY)  # fmt: skip
        pi = np.asarray(model.inertias[j].toDynamicParameters(), dtype=float).copy()
        if pi[0] > 0.0:
            links.append(LinkParameters(link=body, joint=j, pi=pi))
    return LoadedUrdf(
        path=path,
        name=tree.get("model") or path.stem,
        model=model,
        tip=tip_name,
        links=tuple(links),
        package_dirs=roots,
        mesh_files=(),
        visual_loader=None,
        # by the file's names, so that the same locks rebuild the same model
        locked_joints=tuple(
            renamed.get(n, n) for n in full.names[1:] if not model.existJointName(n)
        ),
    )
