"""The one layout module: every block's fields laid end to end without gaps or overlaps, codes unique."""

from __future__ import annotations

import ast
from pathlib import Path

from engine.core import layout

LAYOUT_SOURCE = Path(layout.__file__).read_text()


def _declared() -> dict[str, list[tuple[str, int]]]:
    """Per block variable (``_P``, ...): the constants assigned from its ``field()`` calls, with their widths."""
    out: dict[str, list[tuple[str, int]]] = {}
    for node in ast.parse(LAYOUT_SOURCE).body:
        if not (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)):
            continue
        call = node.value
        if isinstance(call.func, ast.Attribute) and call.func.attr == "field" and isinstance(call.func.value, ast.Name):
            width = call.args[0].value if call.args else 1
            out.setdefault(call.func.value.id, []).append((node.targets[0].id, width))  # type: ignore[union-attr]
    return out


def test_every_block_is_contiguous_from_zero() -> None:
    declared = _declared()
    assert {f"_{block.name}" for block in layout.BLOCKS} == set(declared)
    for block in layout.BLOCKS:
        offset = 0
        for name, width in declared[f"_{block.name}"]:
            assert getattr(layout, name) == offset, name
            offset += width
        assert block.size == offset


def test_the_size_constants_match_the_blocks() -> None:
    sizes = {"P": layout.P_SIZE, "PI": layout.PI_SIZE, "ORB": layout.ORB_SIZE, "EPH": layout.EPH_SIZE,
             "LAW": layout.LAW_FIELDS, "S": layout.S_SIZE, "C": layout.C_SIZE, "F": layout.F_SIZE,
             "A": layout.A_SIZE, "CMD": layout.CMD_WIDTH, "EV": layout.EV_WIDTH, "IV": layout.IV_WIDTH,
             "REC": layout.REC_WIDTH, "NZ": layout.NZ_WIDTH, "TR": layout.TR_WIDTH,
             "MEAS": layout.MEAS_WIDTH}  # fmt: skip
    assert {block.name: block.size for block in layout.BLOCKS} == sizes


def test_codes_are_unique_and_named() -> None:
    assert layout.MODE_NAMES == ("free", "acquisition", "celestial_scan", "offset_scan")
    assert [layout.MODE_CODES[name] for name in layout.MODE_NAMES] == [
        layout.MODE_FREE, layout.MODE_ACQ, layout.MODE_SCAN, layout.MODE_OFFSET
    ]  # fmt: skip
    assert len(set(layout.EVENT_NAMES.values())) == len(layout.EVENT_NAMES)
    assert layout.EVENT_NAMES[layout.EV_PULSE] == "thruster_pulse"


def test_the_scenario_schema_names_the_engine_modes() -> None:
    """The public mode names (schemas may not import the engine) are the layout's, in code order."""
    from typing import get_args

    from schemas.scenario import ModeName

    assert get_args(ModeName) == layout.MODE_NAMES


def test_no_other_engine_module_defines_an_index() -> None:
    """Names of the layout's prefixes are assigned nowhere else in engine/."""
    root = Path(layout.__file__).resolve().parents[1]
    prefixes = ("P_", "PI_", "ORB_", "EPH_", "LAW_", "MODE_", "S_", "C_", "F_", "A_", "CMD_", "EV_", "IV_", "REC_",
                "NZ_", "STATUS_", "TR_", "MEAS_")  # fmt: skip
    offenders = []
    for path in root.rglob("*.py"):
        if path.name == "layout.py" and path.parent.name == "core":
            continue
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.Assign):
                for target in node.targets:
                    if isinstance(target, ast.Name) and target.id.startswith(prefixes) and target.id.isupper():
                        offenders.append(f"{path.relative_to(root)}: {target.id}")
    assert not offenders
