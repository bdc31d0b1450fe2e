"""The checked-in diagrams match the code (regenerate with `hand-drake diagrams`)."""

import re
from pathlib import Path

import pytest

from hand_drake.station.diagrams import expected_diagrams, normalize_graphviz, program_graphviz

DIAGRAMS = Path(__file__).resolve().parents[1] / "diagrams"


def test_checked_in_dot_files_match_the_code():
    for name, text in expected_diagrams().items():
        path = DIAGRAMS / name
        assert path.is_file(), f"{path} is missing: run `hand-drake diagrams`"
        assert path.read_text() == text, f"{path} is stale: run `hand-drake diagrams`"
        assert path.with_suffix(".svg").is_file()


def _systems(dot_text):
    """The names of the systems drawn as blocks (not expanded) in a Drake Graphviz text."""
    return re.findall(r"</B><BR/>\nname=([^\n]*)\n</TD></TR>\n<TR>", dot_text)


def test_station_top_level_is_fig_27():
    # App. C, Fig. 27: the PUMA controller, the VAXstation supervisor, the PC/AT hand
    # servo (with the hand's drives and primary sensors) and the secondary sensors, each one
    # block beside the plant, its SceneGraph and the loggers.
    text = expected_diagrams()["station_default.dot"]
    systems = _systems(text)
    assert len(systems) <= 10, systems
    assert {"plant", "scene_graph", "loggers"} <= set(systems)
    for block in ("PC/AT servo 1.75 ms", "PUMA controller 7 ms", "VAXstation supervisor", "secondary sensors"):
        assert sum(block in name for name in systems) == 1, (block, systems)
    assert "hand_servo" not in text and "hand_drives_and_sensors" not in text  # inside the hand's block


def test_station_wiring_names_every_subsystem():
    text = expected_diagrams()["station_default_wiring.dot"]
    systems = set(_systems(text))
    for system in ("plant", "puma_controller", "hand_servo", "supervisor", "hand_drives_and_sensors",
                   "hand_palm_tactile", "hand_thumb_tip_ft", "log hand.clutch_state"):
        assert system in systems, system


def test_program_diagram_has_the_fig20_branches():
    text = program_graphviz()
    assert 'label="no"' in text and 'label="yes"' in text and "style=dotted" in text


def test_normalization_renumbers_ids_and_sorts_edges():
    a = "digraph _12 {\nsubgraph cluster12diagram {\ns13 [label=a]\ns14 [label=b]\n" \
        "s14:y0:e -> s13:u0:w\ns13:y0:e -> s14:u0:w\n}\n}"
    b = "digraph _40 {\nsubgraph cluster40diagram {\ns41 [label=a]\ns42 [label=b]\n" \
        "s41:y0:e -> s42:u0:w\ns42:y0:e -> s41:u0:w\n}\n}"
    other = b.replace("s42:y0:e -> s41:u0:w", "s42:y1:e -> s41:u0:w")
    assert normalize_graphviz(a) == normalize_graphviz(b)
    assert normalize_graphviz(other) != normalize_graphviz(b)
    assert "_1 {" in normalize_graphviz(a) and "s2 [label=a]" in normalize_graphviz(a)


@pytest.mark.skipif(__import__("shutil").which("dot") is None, reason="Graphviz dot is not installed")
def test_svg_renders(tmp_path):
    from hand_drake.station.diagrams import render_svg

    path = render_svg(program_graphviz(), tmp_path / "p.svg")
    assert path.read_text().lstrip().startswith("<?xml")
