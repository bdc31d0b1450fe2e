"""Rendered diagrams of the station and of the grasp program (``diagrams/``).

``station_default.dot`` is the default station's Drake diagram at depth 1
(``Diagram.GetGraphvizString(max_depth=1)``): the plant and SceneGraph and the station's
Fig. 27 sub-diagrams (the hand with its PC/AT servo, the PUMA controller, the VAXstation
supervisor, the secondary sensors, the loggers) as single blocks, to compare with Fig. 27;
``station_default_wiring.dot`` is the same diagram at full depth, every leaf system and
wire inside the blocks. In both, Drake's process-dependent system ids are renumbered in
order of appearance, so that the files depend only on the code; ``program_fig20.dot``
draws the default grasp program (Fig. 20) as a flow graph. Each ``.dot`` is rendered to
``.svg`` with Graphviz's ``dot``. ``hand-drake diagrams`` regenerates them; a test checks
that the checked-in ``.dot`` files match the code.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from hand_drake.errors import InputError
from hand_drake.grasp.program import ABORT, figure_20_program
from hand_drake.io import atomic_write_text
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario

# Relative to the working directory: run from the repository root to update its diagrams/.
DIAGRAMS_DIR = Path("diagrams")
_ID = re.compile(r"(?<![A-Za-z0-9])(_|s|cluster|clusters)(\d+)(?=[a-z]*\b|\b)")


def normalize_graphviz(text: str) -> str:
    """Renumbers Drake's system ids (``s308``, ``cluster308diagram``, ``_308``) 1, 2, ...
    in order of first appearance, and sorts each run of edge lines (Drake emits edges in
    an order that varies from process to process)."""
    mapping = {}

    def renumber(match):
        number = match.group(2)
        mapping.setdefault(number, str(len(mapping) + 1))
        return match.group(1) + mapping[number]

    lines = _ID.sub(renumber, text).split("\n")
    out, edges = [], []
    for line in lines:
        if " -> " in line:
            edges.append(line)
            continue
        out += sorted(edges)
        edges = []
        out.append(line)
    return "\n".join(out + sorted(edges))


def station_graphviz(scenario=None, max_depth: int | None = 1) -> str:
    """The station's diagram (default scenario) to ``max_depth`` levels of sub-diagrams
    (None: all of them), normalized."""
    return station_graphvizes(scenario, (max_depth,))[0]


def station_graphvizes(scenario=None, depths=(1, None)) -> list:
    """:func:`station_graphviz` at each of ``depths``, from one build of the station."""
    diagram = build_station(scenario or Scenario()).diagram
    return [normalize_graphviz(diagram.GetGraphvizString() if depth is None else
                               diagram.GetGraphvizString(max_depth=depth)) for depth in depths]


def program_graphviz(program=None) -> str:
    """The grasp program as a flow graph: steps in order, success edges solid, failure
    edges dashed red, ``goto`` edges dotted."""
    program = program or figure_20_program()
    lines = ["digraph program {", "rankdir=TB", 'node [shape=box, style="rounded,filled", fillcolor="#eef3fb", '
             'fontname="Helvetica"]', 'end_ok [label="grasp held", shape=oval, fillcolor="#c8ecc8"]',
             'end_fail [label="grasp failed", shape=oval, fillcolor="#f6c9c9"]']
    for i, step in enumerate(program.steps):
        label = (f"[{step.label}]\\n" if step.label else "") + step.primitive
        if step.params:
            label += "\\n" + ", ".join(f"{k}={v}" for k, v in step.params.items())
        shape = ', shape=diamond, fillcolor="#f7ecd0"' if step.primitive == "closure" else ""
        lines.append(f'n{i} [label="{label}"{shape}]')
    for i, step in enumerate(program.steps):
        if step.primitive == "finish":
            lines.append(f"n{i} -> end_ok")
            continue
        if step.primitive == "goto":
            lines.append(f'n{i} -> n{program.index_of(step.params["label"])} [style=dotted]')
            continue
        nxt = f"n{i + 1}" if i + 1 < len(program.steps) else "end_ok"
        lines.append(f'{f"n{i}"} -> {nxt} [label="{"yes" if step.primitive == "closure" else ""}"]')
        target = "end_fail" if step.on_failure == ABORT else f"n{program.index_of(step.on_failure)}"
        label = "no" if step.primitive == "closure" else "fails"
        lines.append(f'n{i} -> {target} [style=dashed, color="#b03030", fontcolor="#b03030", label="{label}"]')
    lines.append("}")
    return "\n".join(lines) + "\n"


def render_svg(dot_text: str, svg_path: Path) -> Path:
    dot = shutil.which("dot")
    if dot is None:
        raise InputError("Graphviz 'dot' is not installed (Debian: apt-get install graphviz)")
    svg = subprocess.run([dot, "-Tsvg"], input=dot_text, capture_output=True, text=True, check=True).stdout
    return atomic_write_text(svg_path, svg)


def expected_diagrams() -> dict:
    """{file name: dot text} of every diagram the code defines."""
    top, wiring = station_graphvizes()
    return {"station_default.dot": top, "station_default_wiring.dot": wiring, "program_fig20.dot": program_graphviz()}


def write_diagrams(out_dir=DIAGRAMS_DIR) -> list:
    """Writes every ``.dot`` and its ``.svg`` into ``out_dir``; returns the paths."""
    out = Path(out_dir)
    paths = []
    for name, text in expected_diagrams().items():
        dot_path = atomic_write_text(out / name, text)
        paths += [dot_path, render_svg(text, dot_path.with_suffix(".svg"))]
    return paths
