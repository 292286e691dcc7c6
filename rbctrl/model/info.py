"""A description of a robot for people (text) and programs (JSON)."""

from __future__ import annotations

import numpy as np

__all__ = ["robot_info", "robot_info_text"]


def robot_info(robot) -> dict:
    """Degrees of freedom, joints (limits, effort, friction), link masses, the joints locked
    and the meshes that cannot be used (drawn as stand-ins, :mod:`rbctrl.model.standins`)."""
    joints = []
    for j, name in enumerate(robot.joint_names, start=1):
        iq, iv = robot.model.idx_qs[j], robot.model.idx_vs[j]
        nq = robot.model.nqs[j]
        joints.append(
            {
                "name": name,
                "type": robot.model.joints[j].shortname(),
                "lower": [float(x) for x in robot.lower[iq : iq + nq]],
                "upper": [float(x) for x in robot.upper[iq : iq + nq]],
                "effort": float(robot.effort_limit[iv]),
                "velocity": float(robot.velocity_limit[iv]),
                "damping": float(robot.viscous[iv]),
                "friction": float(robot.coulomb[iv]),
            }
        )
    masses = robot.link_masses
    return {
        "name": robot.name,
        "urdf": str(robot.urdf_path),
        "nq": robot.nq,
        "nv": robot.nv,
        "tip": robot.tip,
        "total_mass": float(sum(masses.values())),
        "joints": joints,
        "links": [{"name": k, "mass": v} for k, v in masses.items()],
        "locked_joints": list(getattr(robot, "locked_joints", ())),
        "unusable_meshes": [
            {"filename": f, "reason": r} for f, r in getattr(robot, "missing_meshes", ())
        ],
    }


def _fmt(values: list[float]) -> str:
    return ",".join("inf" if not np.isfinite(v) else f"{v:.4g}" for v in values)


def robot_info_text(robot) -> str:
    """The same as :func:`robot_info`, as aligned text."""
    info = robot_info(robot)
    lines = [
        f"{info['name']}: {info['nv']} DoF (nq = {info['nq']}), tip frame '{info['tip']}', "
        f"moving mass {info['total_mass']:.4g} kg",
        f"URDF: {info['urdf']}",
        "",
        f"{'joint':<24}{'type':<16}{'lower':>10}{'upper':>10}{'effort':>9}"
        f"{'damping':>9}{'coulomb':>9}",
    ]
    for j in info["joints"]:
        lines.append(
            f"{j['name']:<24}{j['type']:<16}{_fmt(j['lower']):>10}{_fmt(j['upper']):>10}"
            f"{j['effort']:>9.4g}{j['damping']:>9.4g}{j['friction']:>9.4g}"
        )
    lines += ["", f"{'link':<32}{'mass [kg]':>12}"]
    lines += [f"{lk['name']:<32}{lk['mass']:>12.5g}" for lk in info["links"]]
    if info["locked_joints"]:
        lines += ["", f"locked joints: {', '.join(info['locked_joints'])}"]
    if info["unusable_meshes"]:
        lines += [
            "",
            f"{len(info['unusable_meshes'])} mesh(es) unusable (links drawn as stand-ins):",
        ]
        lines += [f"  {m['reason']}" for m in info["unusable_meshes"]]
    return "\n".join(lines)
