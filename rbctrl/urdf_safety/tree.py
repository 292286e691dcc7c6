"""The kinematic tree of an untrusted URDF: names, joint types, parents, root, cycles, mimics.

A URDF describes a tree whose nodes are links and whose edges are joints
``(name, parent, child)``. Pinocchio (pin 4.1) accepts a link with two parents and loops
forever or crashes on some cycles, so :func:`check_tree` establishes, iteratively (deep
chains must not hit Python's recursion limit): unique link and joint names, edges between
existing links, at most one parent per link, exactly one root and every link reachable
from it. Each refusal is a :class:`~rbctrl.errors.UrdfStructureError` (or
:class:`~rbctrl.errors.UrdfJointTypeError`) naming the element and the value.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from rbctrl.errors import UrdfJointTypeError, UrdfStructureError
from rbctrl.urdf_safety.report import JointInfo

__all__ = [
    "ALLOWED_JOINT_TYPES",
    "check_joint_type",
    "check_mimics",
    "check_tree",
    "welded_to_world",
]

#: Joint types rbctrl models; floating and planar bases are out of scope.
ALLOWED_JOINT_TYPES = ("revolute", "prismatic", "continuous", "fixed")


def check_joint_type(kind: str | None, name: str) -> str:
    """``kind`` if it is one of :data:`ALLOWED_JOINT_TYPES` (case-sensitive, as urdfdom)."""
    if kind not in ALLOWED_JOINT_TYPES:
        why = " (floating-base and planar joints are not supported)" if kind in (
            "floating", "planar") else ""  # fmt: skip
        raise UrdfJointTypeError(
            f"joint {name!r}: type {kind!r} is not one of {list(ALLOWED_JOINT_TYPES)}{why}",
            element=f"joint '{name}'",
            value=kind,
        )
    return kind


def check_mimics(joints: Iterable[JointInfo]) -> None:
    """Every ``<mimic joint=...>`` names a movable joint of the same robot."""
    joints = tuple(joints)
    movable = {j.name for j in joints if j.type != "fixed"}
    for j in joints:
        if j.mimic is not None and j.mimic not in movable:
            raise UrdfStructureError(
                f"joint {j.name!r}: <mimic joint={j.mimic!r}> names no movable joint",
                element=f"joint '{j.name}'",
                value=j.mimic,
            )


def check_tree(links: Sequence[str], edges: Sequence[tuple[str, str, str]]) -> str:
    """Unique names, known links, one parent per link, one root, no cycle; returns the root.

    Args:
        links: link names in document order.
        edges: ``(joint, parent link, child link)`` per joint, in document order.
    """
    for what, names in (("link", links), ("joint", [e[0] for e in edges])):
        seen: set[str] = set()
        for n in names:
            if n in seen:
                raise UrdfStructureError(
                    f"duplicate {what} name {n!r}", element=f"{what} '{n}'", value=n
                )
            seen.add(n)
    known, parent_of = set(links), {}
    for joint, parent, child in edges:
        where = f"joint '{joint}'"
        for role, link in (("parent", parent), ("child", child)):
            if link not in known:
                raise UrdfStructureError(
                    f"{where}: {role} link {link!r} does not exist", element=where, value=link
                )
        if child in parent_of:
            raise UrdfStructureError(
                f"link {child!r} has two parents: joint {parent_of[child][0]!r} and {joint!r}",
                element=where,
                value=child,
            )
        parent_of[child] = (joint, parent)
    roots = [n for n in links if n not in parent_of]
    if len(roots) != 1:
        raise UrdfStructureError(
            f"expected exactly one root link (a link without parent), found {roots}"
            + (" (the links form a cycle)" if not roots else ""),
            element="robot",
            value=roots,
        )
    children: dict[str, list[str]] = {}
    for _, parent, child in edges:
        children.setdefault(parent, []).append(child)
    reached, stack = {roots[0]}, [roots[0]]
    while stack:  # iterative: deep chains must not hit the recursion limit
        for child in children.get(stack.pop(), ()):
            reached.add(child)
            stack.append(child)
    if len(reached) != len(links):
        start = next(n for n in links if n not in reached)
        cycle, link = [start], parent_of[start][1]
        while link != start and link not in cycle:
            cycle.append(link)
            link = parent_of[link][1]
        cycle = cycle[cycle.index(link) :]
        raise UrdfStructureError(
            f"links {cycle} form a cycle not connected to root {roots[0]!r}",
            element=f"link '{start}'",
            value=cycle,
        )
    return roots[0]


def welded_to_world(root_link: str, joints: Sequence[JointInfo]) -> set[str]:
    """The root link and every link reached from it through fixed joints only."""
    welded, grew = {root_link}, True
    while grew:
        grew = False
        for j in joints:
            if j.type == "fixed" and j.parent in welded and j.child not in welded:
                welded.add(j.child)
                grew = True
    return welded
