"""Untrusted-URDF checks on bytes before Pinocchio reads them: XML limits and structure
(:mod:`.checks`), numeric values (:mod:`.values`), the kinematic tree (:mod:`.tree`), paths
confined to package folders (:mod:`.paths`) and the validation report (:mod:`.report`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.urdf_safety.checks import INERTIA_RTOL as INERTIA_RTOL
    from rbctrl.urdf_safety.checks import MAX_JOINTS as MAX_JOINTS
    from rbctrl.urdf_safety.checks import MAX_URDF_BYTES as MAX_URDF_BYTES
    from rbctrl.urdf_safety.checks import JointInfo as JointInfo
    from rbctrl.urdf_safety.checks import LinkInfo as LinkInfo
    from rbctrl.urdf_safety.checks import UrdfReport as UrdfReport
    from rbctrl.urdf_safety.checks import resolve_mesh_path as resolve_mesh_path
    from rbctrl.urdf_safety.checks import validate_urdf as validate_urdf
    from rbctrl.urdf_safety.collada import check_dae as check_dae
    from rbctrl.urdf_safety.geometry import build_model as build_model
    from rbctrl.urdf_safety.geometry import build_visual_model as build_visual_model
    from rbctrl.urdf_safety.geometry import captured_stderr as captured_stderr
    from rbctrl.urdf_safety.gltf import MAX_SCENE_DEPTH as MAX_SCENE_DEPTH
    from rbctrl.urdf_safety.gltf import checked_gltf as checked_gltf
    from rbctrl.urdf_safety.gltf import scene_weight as scene_weight
    from rbctrl.urdf_safety.inertials import LinkInertial as LinkInertial
    from rbctrl.urdf_safety.inertials import read_inertials as read_inertials
    from rbctrl.urdf_safety.inertials import rpy_matrix as rpy_matrix
    from rbctrl.urdf_safety.lexical import MAX_ATTRIBUTES_PER_ELEMENT as MAX_ATTRIBUTES_PER_ELEMENT
    from rbctrl.urdf_safety.lexical import MAX_XML_ATTRIBUTES as MAX_XML_ATTRIBUTES
    from rbctrl.urdf_safety.lexical import check_attributes as check_attributes
    from rbctrl.urdf_safety.lexical import check_markup as check_markup
    from rbctrl.urdf_safety.lexical import check_top_materials as check_top_materials
    from rbctrl.urdf_safety.lexical import decode_utf8 as decode_utf8
    from rbctrl.urdf_safety.meshes import MAX_DRAWN_BYTES as MAX_DRAWN_BYTES
    from rbctrl.urdf_safety.meshes import MAX_MESH_BYTES as MAX_MESH_BYTES
    from rbctrl.urdf_safety.meshes import MAX_MESH_TOTAL_BYTES as MAX_MESH_TOTAL_BYTES
    from rbctrl.urdf_safety.meshes import MESH_FORMATS as MESH_FORMATS
    from rbctrl.urdf_safety.meshes import CheckedMesh as CheckedMesh
    from rbctrl.urdf_safety.meshes import UnsupportedMeshError as UnsupportedMeshError
    from rbctrl.urdf_safety.meshes import cap_drawn as cap_drawn
    from rbctrl.urdf_safety.meshes import check_mesh as check_mesh
    from rbctrl.urdf_safety.meshes import read_meshes as read_meshes
    from rbctrl.urdf_safety.paths import LFS_POINTER_PREFIX as LFS_POINTER_PREFIX
    from rbctrl.urdf_safety.paths import infer_package_dirs as infer_package_dirs
    from rbctrl.urdf_safety.paths import mesh_problem as mesh_problem
    from rbctrl.urdf_safety.paths import narrow_package_dirs as narrow_package_dirs
    from rbctrl.urdf_safety.paths import read_untrusted_file as read_untrusted_file
    from rbctrl.urdf_safety.paths import resolve_link_meshes as resolve_link_meshes
    from rbctrl.urdf_safety.tree import ALLOWED_JOINT_TYPES as ALLOWED_JOINT_TYPES
    from rbctrl.urdf_safety.tree import check_joint_type as check_joint_type
    from rbctrl.urdf_safety.tree import check_mimics as check_mimics
    from rbctrl.urdf_safety.tree import check_tree as check_tree
    from rbctrl.urdf_safety.tree import welded_to_world as welded_to_world
    from rbctrl.urdf_safety.urdf_model import parse_urdf_model as parse_urdf_model
    from rbctrl.urdf_safety.urdf_model import urdf_model_bytes as urdf_model_bytes
    from rbctrl.urdf_safety.values import AXIS_MIN_NORM as AXIS_MIN_NORM
    from rbctrl.urdf_safety.values import check_axis as check_axis
    from rbctrl.urdf_safety.values import check_inertia as check_inertia
    from rbctrl.urdf_safety.values import dynamics_values as dynamics_values
    from rbctrl.urdf_safety.values import inertia_verdict as inertia_verdict
    from rbctrl.urdf_safety.values import limit_values as limit_values
    from rbctrl.urdf_safety.values import number_attr as number_attr
    from rbctrl.urdf_safety.values import parse_number as parse_number
    from rbctrl.urdf_safety.values import require_ascii as require_ascii
    from rbctrl.urdf_safety.values import require_nonneg as require_nonneg
    from rbctrl.urdf_safety.values import vector_attr as vector_attr

__all__ = [
    "ALLOWED_JOINT_TYPES",
    "AXIS_MIN_NORM",
    "CheckedMesh",
    "INERTIA_RTOL",
    "JointInfo",
    "LFS_POINTER_PREFIX",
    "LinkInertial",
    "LinkInfo",
    "MAX_ATTRIBUTES_PER_ELEMENT",
    "MAX_DRAWN_BYTES",
    "MAX_JOINTS",
    "MAX_MESH_BYTES",
    "MAX_MESH_TOTAL_BYTES",
    "MAX_SCENE_DEPTH",
    "MAX_URDF_BYTES",
    "MAX_XML_ATTRIBUTES",
    "MESH_FORMATS",
    "UnsupportedMeshError",
    "UrdfReport",
    "build_model",
    "build_visual_model",
    "cap_drawn",
    "captured_stderr",
    "check_attributes",
    "check_axis",
    "check_dae",
    "check_inertia",
    "check_joint_type",
    "check_markup",
    "check_mesh",
    "check_mimics",
    "check_top_materials",
    "check_tree",
    "checked_gltf",
    "decode_utf8",
    "dynamics_values",
    "inertia_verdict",
    "infer_package_dirs",
    "limit_values",
    "mesh_problem",
    "narrow_package_dirs",
    "number_attr",
    "parse_number",
    "parse_urdf_model",
    "read_inertials",
    "read_meshes",
    "read_untrusted_file",
    "require_ascii",
    "require_nonneg",
    "resolve_link_meshes",
    "resolve_mesh_path",
    "rpy_matrix",
    "scene_weight",
    "urdf_model_bytes",
    "validate_urdf",
    "vector_attr",
    "welded_to_world",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ALLOWED_JOINT_TYPES": "tree",
        "AXIS_MIN_NORM": "values",
        "CheckedMesh": "meshes",
        "INERTIA_RTOL": "checks",
        "JointInfo": "checks",
        "LFS_POINTER_PREFIX": "paths",
        "LinkInertial": "inertials",
        "LinkInfo": "checks",
        "MAX_ATTRIBUTES_PER_ELEMENT": "lexical",
        "MAX_DRAWN_BYTES": "meshes",
        "MAX_JOINTS": "checks",
        "MAX_MESH_BYTES": "meshes",
        "MAX_MESH_TOTAL_BYTES": "meshes",
        "MAX_SCENE_DEPTH": "gltf",
        "MAX_URDF_BYTES": "checks",
        "MAX_XML_ATTRIBUTES": "lexical",
        "MESH_FORMATS": "meshes",
        "UnsupportedMeshError": "meshes",
        "UrdfReport": "checks",
        "build_model": "geometry",
        "build_visual_model": "geometry",
        "cap_drawn": "meshes",
        "captured_stderr": "geometry",
        "check_attributes": "lexical",
        "check_axis": "values",
        "check_dae": "collada",
        "check_inertia": "values",
        "check_joint_type": "tree",
        "check_markup": "lexical",
        "check_mesh": "meshes",
        "check_mimics": "tree",
        "check_top_materials": "lexical",
        "check_tree": "tree",
        "checked_gltf": "gltf",
        "decode_utf8": "lexical",
        "dynamics_values": "values",
        "inertia_verdict": "values",
        "infer_package_dirs": "paths",
        "limit_values": "values",
        "mesh_problem": "paths",
        "narrow_package_dirs": "paths",
        "number_attr": "values",
        "parse_number": "values",
        "parse_urdf_model": "urdf_model",
        "read_inertials": "inertials",
        "read_meshes": "meshes",
        "read_untrusted_file": "paths",
        "require_ascii": "values",
        "require_nonneg": "values",
        "resolve_link_meshes": "paths",
        "resolve_mesh_path": "checks",
        "rpy_matrix": "inertials",
        "scene_weight": "gltf",
        "urdf_model_bytes": "urdf_model",
        "validate_urdf": "checks",
        "vector_attr": "values",
        "welded_to_world": "tree",
    },
    (
        "checks",
        "collada",
        "geometry",
        "gltf",
        "inertials",
        "lexical",
        "meshes",
        "paths",
        "report",
        "tree",
        "urdf_model",
        "values",
    ),
)
