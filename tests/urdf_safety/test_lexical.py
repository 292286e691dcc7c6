"""Tests of rbctrl.urdf_safety.lexical: the checks refuse what urdfdom reads differently."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pinocchio as pin
import pytest

from rbctrl.errors import UrdfStructureError, UrdfValueError, UrdfXmlError
from rbctrl.urdf_safety.checks import validate_urdf
from rbctrl.urdf_safety.geometry import build_model, captured_stderr
from rbctrl.urdf_safety.lexical import MAX_ATTRIBUTES_PER_ELEMENT

RR = (Path(__file__).resolve().parents[2] / "urdf" / "rr_planar.urdf").read_text("utf-8")
MASS = '<mass value="0.2504"/>'
AXIS = '<axis xyz="0 0 1"/>'
INERTIA = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'

#: name -> (URDF text, error class, words of the message); each one urdfdom reads otherwise.
HOSTILE = {
    "nbsp_in_mass": (RR.replace(MASS, '<mass value="0.2504\u00a0"/>'), UrdfValueError, "U+00A0"),
    "fullwidth_digits": (RR.replace(MASS, '<mass value="１.５"/>'), UrdfValueError, "U+FF11"),
    "trailing_space": (RR.replace(MASS, '<mass value="0.2504 "/>'), UrdfValueError, "ends with"),
    "nbsp_in_vector": (RR.replace(AXIS, '<axis xyz="0\u00a00 1"/>', 1), UrdfValueError, "U+00A0"),
    "tab_reference": (RR.replace(AXIS, '<axis xyz="0&#9;0 1"/>', 1), UrdfValueError, "U+0009"),
    "newline_literal": (RR.replace(AXIS, '<axis xyz="0\n0 1"/>', 1), UrdfXmlError, "line break"),
    "tab_literal": (RR.replace(AXIS, '<axis xyz="0\t0 1"/>', 1), UrdfXmlError, "line break"),
    "processing_instruction": (
        RR.replace('<link name="world"/>', '<?foo bar?><link name="world"/>'),
        UrdfXmlError,
        "processing instruction",
    ),
    "duplicate_material": (
        RR.replace('<material name="blue">', '<material name="steel"/><material name="blue">'),
        UrdfStructureError,
        "duplicate top-level material",
    ),
    "tiny_negative_izz": (
        RR.replace(
            INERTIA,
            INERTIA.replace('ixx="0"', 'ixx="1e-3"')
            .replace('iyy="0"', 'iyy="1e-3"')
            .replace('izz="0"', 'izz="-1e-9"'),
            1,
        ),
        UrdfValueError,
        "diagonal moment is negative",
    ),  # fmt: skip
    "latin1_declared": (
        RR.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="latin-1"?>'),
        UrdfXmlError,
        "declared encoding",
    ),
}


def _write(tmp_path: Path, name: str, text: str | bytes) -> Path:
    path = tmp_path / f"{name}.urdf"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    return path


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_disagreement_is_refused_in_one_line(tmp_path, case):
    """Each input urdfdom parses differently is refused with its own class and words."""
    text, cls, words = HOSTILE[case]
    with pytest.raises(cls, match=re.escape(words)) as info:
        validate_urdf(_write(tmp_path, case, text))
    assert "\n" not in str(info.value).strip()


@pytest.mark.parametrize("case", ["nbsp_in_mass", "trailing_space", "fullwidth_digits"])
def test_refused_scalars_are_the_ones_urdfdom_drops(case):
    """Pinocchio loads these files with link1's mass lost and urdfdom errors on stderr."""
    with captured_stderr() as lines:
        model = pin.buildModelFromXML(HOSTILE[case][0])
    assert any("Error" in s for s in lines)
    assert model.inertias[1].mass == 0.0  # 0.2504 [kg] silently dropped


def test_utf16_file_is_refused(tmp_path):
    """A UTF-16 file with its BOM is refused instead of failing to decode later."""
    with pytest.raises(UrdfXmlError, match="UTF-16"):
        validate_urdf(_write(tmp_path, "u16", RR.encode("utf-16")))


@pytest.mark.parametrize(
    "text",
    [RR.replace(MASS, '<mass value=" 0.2504"/>'), RR.replace(AXIS, '<axis xyz=" 0  0 1 "/>'),
     "\ufeff" + RR],
)  # fmt: skip
def test_forms_urdfdom_reads_alike_stay_accepted(tmp_path, text):
    """Leading spaces, doubled separators and a UTF-8 BOM parse identically in both views."""
    report = validate_urdf(_write(tmp_path, "ok", text))
    with captured_stderr() as lines:
        model = build_model(text.encode("utf-8"))
    assert lines == []
    assert model.inertias[model.getJointId("joint1")].mass == pytest.approx(report.links[2].mass)


def test_attribute_cap_bounds_the_quadratic_parse(tmp_path):
    """One element over the cap is refused; at the cap, Pinocchio parses in well under 1 s."""
    at_cap = " ".join(f'a{i}="1"' for i in range(MAX_ATTRIBUTES_PER_ELEMENT - 1))
    ok = RR.replace('<robot name="rr_planar">', f'<robot name="rr_planar" {at_cap}>')
    validate_urdf(_write(tmp_path, "cap", ok))
    t0 = time.perf_counter()
    build_model(ok.encode("utf-8"))
    assert time.perf_counter() - t0 < 1.0
    over = ok.replace("<robot ", '<robot extra="1" extra2="1" ', 1)
    with pytest.raises(UrdfXmlError, match="attributes"):
        validate_urdf(_write(tmp_path, "over", over))


def test_urdfdom_error_becomes_one_refusal():
    """If urdfdom prints an Error line, build_model refuses instead of returning a model."""
    with pytest.raises(UrdfXmlError, match="urdfdom cannot read it"):
        build_model(HOSTILE["trailing_space"][0].encode("utf-8"), "x.urdf")
