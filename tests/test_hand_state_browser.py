"""The recording of the hand-state display in a real headless Chromium (issue 14, item 6):
the static HTML's scene tree holds every tactile array with all its taxels, the taxels'
colours change during flex (grey while the arm approaches, coloured once the links touch the
can), the clutch stripes turn to "slipping" as the clutches break away, and the label names
the running primitive."""

from dataclasses import replace

import pytest

from hand_drake.hand.clutch_state_machine import ENGAGED, SLIPPING
from hand_drake.station.tactile_colour_scale import CLUTCH_RGB, LEVEL_RGB, linear_rgb
from meshcat_browser import CHROMIUM, CHROMIUM_ARGS, chromium_available

pytestmark = [pytest.mark.browser, pytest.mark.slow,
              pytest.mark.skipif(not chromium_available(), reason="Debian chromium is not installed (apt-get install chromium)")]

FINGERS = ("thumb", "finger_a", "finger_b")
MAX_HTML_BYTES = 20_000_000

# Everything the page shows of the display at animation time t: per array the taxel colours
# (linear RGB, as three.js holds them), per finger the stripe's colour, the visible labels.
SAMPLE_JS = """(t) => {
  viewer.animator.seek(t); viewer.animator.pause();
  const find = (p) => viewer.scene_tree.find(p);
  const colour = (node) => { const c = node.children['<object>'].object.material.color; return [c.r, c.g, c.b]; };
  const arrays = {};
  for (const [name, array] of Object.entries(find(['hand_drake', 'tactile']).children)) {
    arrays[name] = Object.values(array.children).filter(n => n.children['<object>']).map(colour);
  }
  const clutch = {};
  for (const [finger, node] of Object.entries(find(['hand_drake', 'clutch']).children)) clutch[finger] = colour(node);
  const labels = Object.entries(find(['hand_drake', 'status']).children).filter(([k, n]) => n.object.visible).map(([k]) => k);
  return {arrays, clutch, labels};
}"""


def _close(a, b, tol=0.02):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """The default grasp, shown and recorded up to just after flex."""
    from hand_drake.episode.runner import run_episode
    from hand_drake.station.scenario import Scenario, VisualizationConfig
    from hand_drake.visualization import start_meshcat, write_static_html

    scenario = replace(Scenario(), visualization=VisualizationConfig(show_hand_state=True), max_sim_time_s=6.6)
    meshcat = start_meshcat()
    result = run_episode(scenario, meshcat=meshcat, record=True)
    html = write_static_html(result.station.visualizer, meshcat, tmp_path_factory.mktemp("hand_state") / "grasp.html")
    spans = {r["name"]: (r["t_start"], r["t_end"]) for r in result.report["primitives"]}
    return html, result.station, spans


@pytest.fixture(scope="module")
def page(recording):
    from playwright.sync_api import sync_playwright

    html = recording[0]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 960, "height": 720})
            page.goto(html.as_uri())
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.animator.duration > 0",
                                   timeout=300000)
            yield page
        finally:
            browser.close()


def test_the_recording_stays_small(recording):
    assert recording[0].stat().st_size < MAX_HTML_BYTES


def test_the_scene_tree_holds_every_array_with_all_its_taxels(recording, page):
    _, station, _ = recording
    seen = page.evaluate(SAMPLE_JS, 0.0)
    arrays = {n: s for n, s in station.sensors.items() if hasattr(s, "grid")}
    assert set(seen["arrays"]) == set(arrays)
    for name, sensor in arrays.items():
        assert len(seen["arrays"][name]) == sensor.config.num_taxels, name
    assert set(seen["clutch"]) == set(FINGERS)


def test_taxel_colours_and_clutch_marks_change_during_flex(recording, page):
    _, _, spans = recording
    grey = linear_rgb(LEVEL_RGB[0])
    approach, flex = spans["approach"], spans["flex"]

    def coloured(sample, name):
        return sum(not _close(c, grey) for c in sample["arrays"][name])

    before = page.evaluate(SAMPLE_JS, 0.5 * (approach[0] + approach[1]))
    for name in before["arrays"]:
        assert coloured(before, name) == 0, f"{name} shows pressure while the arm approaches"
    for finger in FINGERS:
        assert _close(before["clutch"][finger], linear_rgb(CLUTCH_RGB[ENGAGED])), finger
        assert coloured(page.evaluate(SAMPLE_JS, flex[0]), f"hand_{finger}_link1_tactile") == 0

    after = page.evaluate(SAMPLE_JS, flex[1] + 0.05)
    assert coloured(after, "hand_palm_tactile") >= 1
    for finger in FINGERS:
        assert coloured(after, f"hand_{finger}_link1_tactile") >= 3, finger

    # Every clutch breaks away on the can during flex: its stripe turns to "slipping".
    samples = [page.evaluate(SAMPLE_JS, flex[0] + k * 0.05) for k in range(int((flex[1] - flex[0]) / 0.05) + 1)]
    slipping = linear_rgb(CLUTCH_RGB[SLIPPING])
    for finger in FINGERS:
        assert any(_close(s["clutch"][finger], slipping) for s in samples), finger


def test_the_label_names_the_running_primitive(recording, page):
    _, station, spans = recording
    labels = station.hand_state_display.label_paths()
    for primitive in ("approach", "flex"):
        start, end = spans[primitive]
        shown = page.evaluate(SAMPLE_JS, 0.5 * (start + end))["labels"]
        expected = labels[f"attempt 1 · +0° · {primitive}"].rsplit("/", 1)[1]
        assert shown == [expected], (primitive, shown)
