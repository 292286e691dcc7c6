"""Exceptions raised by rbctrl.

Every error derives from :class:`RbctrlError`, so callers (and the CLI) can catch one
class. Subclasses carry the context that explains the failure as attributes: the URDF
element, the offending value, the expected shape or range, the simulation time, ...
The message always names the offending value, so a one-line print is enough.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "DesignFileError",
    "DivergenceError",
    "ExportError",
    "InfeasibleError",
    "InvalidInputError",
    "ModelError",
    "PolytopeError",
    "RbctrlError",
    "SimulationError",
    "SolverError",
    "SynthesisError",
    "UncertaintyError",
    "UnsafePathError",
    "UrdfError",
    "UrdfFileError",
    "UrdfJointTypeError",
    "UrdfStructureError",
    "UrdfValueError",
    "UrdfXmlError",
]


class RbctrlError(Exception):
    """Root of every error raised by rbctrl.

    Keyword arguments given at construction are kept in :attr:`context` and as
    attributes, e.g. ``err.element`` or ``err.value``.
    """

    def __init__(self, message: str, **context: Any) -> None:
        super().__init__(message)
        self.message = message
        self.context = dict(context)
        for key, val in context.items():
            setattr(self, key, val)


class UrdfError(RbctrlError):
    """A URDF file was refused before Pinocchio saw it (``element``, ``value``)."""


class UrdfFileError(UrdfError):
    """The URDF path is not a readable regular file of acceptable size."""


class UrdfXmlError(UrdfError):
    """The URDF is not strict, well-formed XML (or uses DTDs / entities)."""


class UrdfStructureError(UrdfError):
    """The kinematic tree is broken: cycles, several roots, missing or duplicate names."""


class UrdfValueError(UrdfError):
    """A number in the URDF is non-finite or physically invalid (mass, inertia, axis, ...)."""


class UrdfJointTypeError(UrdfError):
    """A joint type rbctrl does not support (floating, planar, unknown)."""


class UnsafePathError(UrdfError):
    """A mesh path escapes the robot's package or uses a refused scheme."""


class ModelError(RbctrlError):
    """The dynamic model cannot be built or used (singular M, floating base, bad tip)."""


class InvalidInputError(RbctrlError, ValueError):
    """An array at a public boundary has the wrong shape or non-finite entries."""


class UncertaintyError(RbctrlError):
    """The uncertainty specification or sampling request is invalid."""


class PolytopeError(RbctrlError):
    """A polytope cannot be built as requested (unknown method, too many vertices)."""


class SynthesisError(RbctrlError):
    """The H-infinity LMI synthesis failed."""


class InfeasibleError(SynthesisError):
    """The LMIs are infeasible for the requested region and weights."""


class SolverError(SynthesisError):
    """The SDP solver failed or returned an inaccurate solution that does not verify."""


class SimulationError(RbctrlError):
    """A simulation request is invalid."""


class DivergenceError(SimulationError):
    """The simulated state diverged (``time`` [s], ``state``)."""


class DesignFileError(RbctrlError):
    """A design.json or results file is missing keys or belongs to another robot."""


class ExportError(RbctrlError):
    """An animation or report could not be exported."""
