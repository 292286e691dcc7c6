"""Polytopes of error models, Eqs. (21)–(22): vertices (:mod:`.vertex`), the paper's, box and
PCA builders (:mod:`.build`) and LP coverage of samples (:mod:`.coverage`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.polytope.affine_box import AffineBox as AffineBox
    from rbctrl.polytope.affine_box import expand_coordinates as expand_coordinates
    from rbctrl.polytope.affine_box import independent_coordinates as independent_coordinates
    from rbctrl.polytope.build import DEFAULT_MAX_VERTICES as DEFAULT_MAX_VERTICES
    from rbctrl.polytope.build import POLYTOPE_METHODS as POLYTOPE_METHODS
    from rbctrl.polytope.build import Polytope as Polytope
    from rbctrl.polytope.build import Vertex as Vertex
    from rbctrl.polytope.build import build_polytope as build_polytope
    from rbctrl.polytope.build import error_model as error_model
    from rbctrl.polytope.calibrated import CALIBRATION_DRAWS as CALIBRATION_DRAWS
    from rbctrl.polytope.calibrated import CALIBRATION_SHARE as CALIBRATION_SHARE
    from rbctrl.polytope.calibrated import SHAPE_DRAWS as SHAPE_DRAWS
    from rbctrl.polytope.calibrated import PairedModels as PairedModels
    from rbctrl.polytope.calibrated import calibrate as calibrate
    from rbctrl.polytope.calibrated import calibrated_from as calibrated_from
    from rbctrl.polytope.calibrated import calibrated_hybrid as calibrated_hybrid
    from rbctrl.polytope.calibrated import calibration_points as calibration_points
    from rbctrl.polytope.calibrated import shaped_hybrid as shaped_hybrid
    from rbctrl.polytope.coverage import in_hull as in_hull
    from rbctrl.polytope.ellipsoid import ELLIPSOID_METHODS as ELLIPSOID_METHODS
    from rbctrl.polytope.ellipsoid import EllipsoidFrame as EllipsoidFrame
    from rbctrl.polytope.ellipsoid import EllipsoidSet as EllipsoidSet
    from rbctrl.polytope.ellipsoid import ellipsoid_set as ellipsoid_set
    from rbctrl.polytope.ellipsoid import khachiyan as khachiyan
    from rbctrl.polytope.hybrid import BOX_PART as BOX_PART
    from rbctrl.polytope.hybrid import DEFAULT_BOX_RANK as DEFAULT_BOX_RANK
    from rbctrl.polytope.hybrid import RESIDUALS as RESIDUALS
    from rbctrl.polytope.hybrid import HybridFrame as HybridFrame
    from rbctrl.polytope.hybrid import HybridSet as HybridSet
    from rbctrl.polytope.hybrid import assemble as assemble
    from rbctrl.polytope.hybrid import hybrid_set as hybrid_set
    from rbctrl.polytope.physical_box import physical_frame as physical_frame
    from rbctrl.polytope.residual import BLOCK_RTOL as BLOCK_RTOL
    from rbctrl.polytope.residual import FLAT_RTOL as FLAT_RTOL
    from rbctrl.polytope.residual import SHAPE_ITER as SHAPE_ITER
    from rbctrl.polytope.residual import residual_block as residual_block
    from rbctrl.polytope.residual import residual_ellipsoid as residual_ellipsoid
    from rbctrl.polytope.residual import residual_matrices as residual_matrices

__all__ = [
    "AffineBox",
    "BLOCK_RTOL",
    "BOX_PART",
    "CALIBRATION_DRAWS",
    "CALIBRATION_SHARE",
    "DEFAULT_BOX_RANK",
    "DEFAULT_MAX_VERTICES",
    "ELLIPSOID_METHODS",
    "EllipsoidFrame",
    "EllipsoidSet",
    "FLAT_RTOL",
    "HybridFrame",
    "HybridSet",
    "POLYTOPE_METHODS",
    "PairedModels",
    "Polytope",
    "RESIDUALS",
    "SHAPE_DRAWS",
    "SHAPE_ITER",
    "Vertex",
    "assemble",
    "build_polytope",
    "calibrate",
    "calibrated_from",
    "calibrated_hybrid",
    "calibration_points",
    "ellipsoid_set",
    "error_model",
    "expand_coordinates",
    "hybrid_set",
    "in_hull",
    "independent_coordinates",
    "khachiyan",
    "physical_frame",
    "residual_block",
    "residual_ellipsoid",
    "residual_matrices",
    "shaped_hybrid",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "AffineBox": "affine_box",
        "BLOCK_RTOL": "residual",
        "BOX_PART": "hybrid",
        "CALIBRATION_DRAWS": "calibrated",
        "CALIBRATION_SHARE": "calibrated",
        "DEFAULT_BOX_RANK": "hybrid",
        "DEFAULT_MAX_VERTICES": "build",
        "ELLIPSOID_METHODS": "ellipsoid",
        "EllipsoidFrame": "ellipsoid",
        "EllipsoidSet": "ellipsoid",
        "FLAT_RTOL": "residual",
        "HybridFrame": "hybrid",
        "HybridSet": "hybrid",
        "POLYTOPE_METHODS": "build",
        "PairedModels": "calibrated",
        "Polytope": "build",
        "RESIDUALS": "hybrid",
        "SHAPE_DRAWS": "calibrated",
        "SHAPE_ITER": "residual",
        "Vertex": "build",
        "assemble": "hybrid",
        "build_polytope": "build",
        "calibrate": "calibrated",
        "calibrated_from": "calibrated",
        "calibrated_hybrid": "calibrated",
        "calibration_points": "calibrated",
        "ellipsoid_set": "ellipsoid",
        "error_model": "build",
        "expand_coordinates": "affine_box",
        "hybrid_set": "hybrid",
        "in_hull": "coverage",
        "independent_coordinates": "affine_box",
        "khachiyan": "ellipsoid",
        "physical_frame": "physical_box",
        "residual_block": "residual",
        "residual_ellipsoid": "residual",
        "residual_matrices": "residual",
        "shaped_hybrid": "calibrated",
    },
    (
        "affine_box",
        "build",
        "calibrated",
        "coverage",
        "ellipsoid",
        "hybrid",
        "physical_box",
        "residual",
        "vertex",
    ),
)
