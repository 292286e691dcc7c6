"""Byte- and markup-level checks that keep rbctrl's XML view and urdfdom's view the same.

Python's expat and urdfdom's tinyxml2 disagree on a few inputs; measured on pin 4.1:

* a UTF-16 file (with its BOM) parses in expat but not as the UTF-8 string Pinocchio takes;
* a processing instruction inside ``<robot>`` is skipped by expat and is a parse error
  (``XML_ERROR_PARSING_DECLARATION``) in tinyxml2;
* a literal tab, newline or carriage return inside an attribute value is normalised to a
  space by expat (XML 1.0 §3.3.3) and kept by tinyxml2, where urdfdom's vector split on
  ``" "`` then fails;
* two top-level ``<material>`` elements with one name are an error in urdfdom;
* tinyxml2 checks each new attribute against the element's previous ones, so the parse
  time grows as :math:`O(a^2)` in the attributes :math:`a` of one element (10,000: 1.3 s,
  40,000: 15 s); :data:`MAX_ATTRIBUTES_PER_ELEMENT` keeps every element far below that.

Each refusal is a :class:`~rbctrl.errors.UrdfXmlError` or
:class:`~rbctrl.errors.UrdfStructureError` naming the file and the element.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from rbctrl.errors import UrdfStructureError, UrdfXmlError

__all__ = [
    "MAX_ATTRIBUTES_PER_ELEMENT",
    "MAX_XML_ATTRIBUTES",
    "check_attributes",
    "check_markup",
    "check_top_materials",
    "decode_utf8",
]

#: Attributes on one element; example-robot-data peaks at 6 (``<inertia>``).
MAX_ATTRIBUTES_PER_ELEMENT = 64
#: Attributes in the whole file (linear cost in tinyxml2; bounds the work with the size cap).
MAX_XML_ATTRIBUTES = 400_000

_BOMS = (b"\xff\xfe", b"\xfe\xff", b"\x00\x00\xfe\xff")
_DECL = re.compile(r"\A(?:\ufeff)?<\?xml\s[^>]*?\?>")
_ENCODING = re.compile(r"""encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")
_COMMENT_OR_CDATA = re.compile(r"<!--.*?-->|<!\[CDATA\[.*?\]\]>", re.DOTALL)
_TAG = re.compile(r"""<[A-Za-z_:][^\s/>]*((?:\s+[^\s=/>]+\s*=\s*(?:"[^"]*"|'[^']*'))*)\s*/?>""")
_VALUE = re.compile(r"""=\s*(?:"([^"]*)"|'([^']*)')""")


def decode_utf8(data: bytes, where: str) -> str:
    """The text of ``data``, which must be UTF-8 (a UTF-8 BOM is allowed) as Pinocchio
    reads it; UTF-16/32 and a declared encoding other than UTF-8 / ASCII are refused."""
    if data.startswith(_BOMS):
        raise UrdfXmlError(f"URDF {where!r}: UTF-16/32 files are refused; save as UTF-8",
                           element=where)  # fmt: skip
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UrdfXmlError(f"URDF {where!r}: not UTF-8 ({exc.reason} at byte {exc.start})",
                           element=where) from exc  # fmt: skip
    decl = _DECL.match(text)
    enc = _ENCODING.search(decl.group(0)) if decl else None
    if enc and enc.group(1).lower() not in ("utf-8", "utf8", "us-ascii", "ascii"):
        raise UrdfXmlError(
            f"URDF {where!r}: declared encoding {enc.group(1)!r} refused; only UTF-8 is read",
            element=where,
            value=enc.group(1),
        )
    return text


def check_markup(text: str, where: str) -> None:
    """No processing instruction besides the XML declaration, and no literal tab, newline
    or carriage return inside an attribute value (comments and CDATA are skipped)."""
    decl = _DECL.match(text)
    body = _COMMENT_OR_CDATA.sub("", text[decl.end() if decl else 0 :])
    if "<?" in body:
        pi = body[body.index("<?") :][:40].split("\n")[0]
        raise UrdfXmlError(
            f"URDF {where!r}: processing instruction {pi!r} refused (urdfdom cannot parse it)",
            element=where,
            value=pi,
        )
    for tag in _TAG.finditer(body):
        for m in _VALUE.finditer(tag.group(1)):
            value = m.group(1) if m.group(1) is not None else m.group(2)
            if any(c in value for c in "\t\n\r"):
                raise UrdfXmlError(
                    f"URDF {where!r}: attribute value {value!r} holds a tab or line break "
                    f"(in {tag.group(0)[:60]!r}); urdfdom and expat read it differently",
                    element=where,
                    value=value,
                )


def check_attributes(root: ET.Element, where: str) -> None:
    """At most :data:`MAX_ATTRIBUTES_PER_ELEMENT` attributes per element and
    :data:`MAX_XML_ATTRIBUTES` in total (module doc: tinyxml2's quadratic parse)."""
    total = 0
    for elem in root.iter():
        n = len(elem.attrib)
        total += n
        if n > MAX_ATTRIBUTES_PER_ELEMENT or total > MAX_XML_ATTRIBUTES:
            raise UrdfXmlError(
                f"URDF {where!r}: <{elem.tag}> has {n} attributes (limit "
                f"{MAX_ATTRIBUTES_PER_ELEMENT} per element, {MAX_XML_ATTRIBUTES} per file)",
                element=str(elem.tag),
                value=n,
            )


def check_top_materials(root: ET.Element) -> None:
    """Top-level ``<material>`` names are unique (urdfdom refuses a repeated one)."""
    seen: set[str] = set()
    for mat in root.findall("material"):
        name = mat.get("name")
        if name in seen:
            raise UrdfStructureError(
                f"duplicate top-level material name {name!r}",
                element=f"material '{name}'",
                value=name,
            )
        seen.add(name)
