"""Reduce a Pinocchio model to the serial chain that is controlled.

Grippers and fingers are locked at their neutral value by default, recognised by name
(:data:`DEFAULT_LOCK_PATTERN`) or by structure: joints coupled by ``<mimic>`` (a joint that
mimics another, and the joint it mimics) are gripper linkages such as Robotiq's *knuckle*
joints, which one controller input cannot drive independently. A branching tree is reduced
to the chain from the base to a named ``tip`` frame (else an error lists the candidate tips);
every joint beyond the tip is locked.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Sequence

import pinocchio as pin

from rbctrl.errors import ModelError

__all__ = ["DEFAULT_LOCK_PATTERN", "frame_index", "reduce_to_chain"]

#: Joints locked by default: end-effector gripper/finger joints.
DEFAULT_LOCK_PATTERN = re.compile(r"finger|gripper|hand", re.IGNORECASE)
_TIP_PREFERENCE = [
    re.compile(p, re.IGNORECASE)
    for p in (r"tcp", r"tool0", r"end_effector|eef|ee_link", r"flange", r"tip", r"ee|end")
]
_NOT_TIP = re.compile(r"finger", re.IGNORECASE)


def _leaf_frames(model: pin.Model, joints: set[int]) -> list[str]:
    childless = [j for j in joints if not any(model.parents[c] == j for c in joints)]
    return [f.name for f in model.frames if f.parentJoint in childless and f.name != "universe"]


def reduce_to_chain(
    model: pin.Model,
    *,
    locked_joints: Sequence[str] | None = None,
    tip: str | None = None,
    coupled: Collection[str] = (),
) -> tuple[pin.Model, str]:
    """The serial chain of ``model`` ending at ``tip``, with other joints locked.

    Args:
        model: Full Pinocchio model.
        locked_joints: Joint names to lock; default: names matching
            :data:`DEFAULT_LOCK_PATTERN` and the ``coupled`` joints.
        tip: End-effector frame name, required when the moving joints branch.
        coupled: Joints coupled by ``<mimic>`` (locked by default, see module doc).

    Returns:
        The reduced model and the tip frame name.

    Raises:
        ModelError: Floating base, unknown joint or frame, or a branching tree without tip.
    """
    for j in range(1, model.njoints):
        shortname = model.joints[j].shortname()
        if "FreeFlyer" in shortname or "Planar" in shortname or "Spherical" in shortname:
            raise ModelError(
                f"joint {model.names[j]!r} is a {shortname}: floating or multi-DoF bases "
                "are not supported (rbctrl controls fixed-base serial arms)",
                element=model.names[j],
                value=shortname,
            )
    names = list(model.names)
    if locked_joints is None:
        lock = {
            j
            for j in range(1, model.njoints)
            if DEFAULT_LOCK_PATTERN.search(names[j]) or names[j] in coupled
        }
    else:
        unknown = [n for n in locked_joints if n not in names[1:]]
        if unknown:
            raise ModelError(
                f"unknown joints to lock {unknown}; joints are: {', '.join(names[1:])}",
                value=unknown,
            )
        lock = {names.index(n) for n in locked_joints}
    if tip is not None:
        if not model.existFrame(tip):
            moving = set(range(1, model.njoints)) - lock
            cands = ", ".join(_leaf_frames(model, moving) or [f.name for f in model.frames])
            raise ModelError(f"unknown tip frame {tip!r}; candidates: {cands}", value=tip)
        parent = model.frames[frame_index(model, tip)].parentJoint
        support = set(model.supports[parent])
        lock |= {j for j in range(1, model.njoints) if j not in support}
        if locked_joints is None:  # default locks give way to the chain; explicit ones hold
            lock -= support - {0}
    moving = set(range(1, model.njoints)) - lock
    for j in moving:
        children = [c for c in moving if model.parents[c] == j]
        roots = [c for c in moving if model.parents[c] == 0 or model.parents[c] not in moving]
        if len(children) > 1 or len(roots) > 1:
            cands = ", ".join(dict.fromkeys(_leaf_frames(model, moving)))
            raise ModelError(
                f"the kinematic tree branches at joint {names[j]!r}; name the end-effector "
                f"with tip=... (--tip FRAME; candidates: {cands})",
                element=names[j],
                value=cands,
            )
    if not moving:
        raise ModelError("the model has no moving joint to control", value=model.name)
    if tip is None:
        # The deepest moving joint's own frames (not those of locked fingers below it).
        last = max(moving)
        frames = [f.name for f in model.frames if f.parentJoint == last]
        frames = [n for n in frames if not _NOT_TIP.search(n)] or frames
        tip = frames[-1]
        for pattern in _TIP_PREFERENCE:
            preferred = [n for n in frames if pattern.search(n)]
            if preferred:
                tip = preferred[-1]
                break
    try:
        reduced = (
            pin.buildReducedModel(model, sorted(lock), pin.neutral(model))
            if lock
            else pin.Model(model)
        )
    except (ValueError, RuntimeError) as exc:
        raise ModelError(
            f"Pinocchio could not lock joints {[names[j] for j in sorted(lock)]}: {exc}",
            value=sorted(lock),
        ) from exc
    return reduced, tip


def frame_index(model: pin.Model, name: str) -> int:
    """Index of the frame called ``name``, preferring a BODY frame when names repeat."""
    matches = [i for i, f in enumerate(model.frames) if f.name == name]
    if not matches:
        raise ModelError(f"unknown frame {name!r}", value=name)
    bodies = [i for i in matches if model.frames[i].type == pin.FrameType.BODY]
    return (bodies or matches)[-1]
