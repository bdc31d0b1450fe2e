"""Meshcat helpers shared by every demo: live viewer, headless recording, static HTML.

Drake's ``Meshcat`` serves its page and JavaScript from the pydrake wheel, so both the
live page and the static HTML work offline.
"""

from __future__ import annotations

import ipaddress
import logging
import sys
from pathlib import Path

from hand_drake.errors import InputError
from hand_drake.io import atomic_write_text

# Drake's own default (``MeshcatParams.host`` = "*") listens on every interface: anyone on
# the network could open the page (and, on the bench, command the simulation).
DEFAULT_MESHCAT_HOST = "localhost"
_LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "::1")


def is_loopback_host(host: str) -> bool:
    """True when ``host`` serves this machine only (localhost, 127.0.0.0/8, ::1)."""
    if host in _LOOPBACK_HOSTS:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def start_meshcat(host: str = DEFAULT_MESHCAT_HOST):
    """Starts a Meshcat server listening on ``host`` only (default: localhost; "*" or
    "0.0.0.0" for every interface) on the first free port from 7000, and returns it; print
    ``web_url()``. Drake's own INFO line about the server is held back: a live CLI prints
    the URL itself, and a headless recording has no page to visit.

    Raises:
        InputError: Meshcat cannot listen on ``host`` (not an address of this machine).
    """
    from pydrake.geometry import Meshcat, MeshcatParams  # pydrake sets up the "drake" logger on import

    params = MeshcatParams(host=host)
    try:
        if ipaddress.ip_address(host).version == 6:
            params.web_url_pattern = "http://[{host}]:{port}"
    except ValueError:
        pass  # a host name, or "*"
    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        return Meshcat(params)
    except RuntimeError as e:
        raise InputError(f"--host {host!r}: Meshcat cannot listen on this address ({e}); give an address of "
                         "this machine, localhost (the default) or 0.0.0.0 for every interface") from None
    finally:
        logger.setLevel(level)


def meshcat_for_cli(live: bool, recording: bool, *, host: str = DEFAULT_MESHCAT_HOST, command: str = "hand-drake"):
    """The CLIs' Meshcat: started when the run is shown live or recorded, else None; a live
    one's URL is printed (``Meshcat: <url>``) before the simulation starts. A ``host`` that
    is not loopback gets a one-line warning on stderr (``<command>: warning: ...``)."""
    if not (live or recording):
        return None
    meshcat = start_meshcat(host)
    if not is_loopback_host(host):
        print(f"{command}: warning: Meshcat serves on {host!r} (port {meshcat.port()}), not only on this machine: "
              "anyone who can reach that address can open the viewer", file=sys.stderr, flush=True)
    if live:
        print(f"Meshcat: {meshcat.web_url()}", flush=True)
    return meshcat


def add_meshcat_visualizer(builder, scene_graph, meshcat, *, show_contacts_plant=None, publish_period_s=None):
    """Adds illustration (and, given a plant, contact-force arrows) to ``meshcat``. The
    illustration is published every ``publish_period_s`` of simulated time (None: Drake's
    default, 1/64 s), the arrows as often but never more often than Drake's default for
    them (1/32 s).

    Returns the ``MeshcatVisualizer`` so that a caller can record it.
    """
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role
    from pydrake.multibody.meshcat import ContactVisualizer, ContactVisualizerParams

    params = MeshcatVisualizerParams(role=Role.kIllustration, prefix="illustration")
    arrows = ContactVisualizerParams(newtons_per_meter=1000.0, newton_meters_per_meter=100.0, radius=0.002)
    if publish_period_s is not None:
        params.publish_period = publish_period_s
        arrows.publish_period = max(arrows.publish_period, publish_period_s)
    visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
    if show_contacts_plant is not None:
        ContactVisualizer.AddToBuilder(
            builder, show_contacts_plant, meshcat,
            arrows,  # 1 cm of arrow per 10 N: the hand's contact forces (≈ 5–60 N) stay on screen
        )
    return visualizer


def write_static_html(visualizer, meshcat, path) -> Path:
    """Stops a recording started with ``visualizer.StartRecording()``, publishes it and
    writes Meshcat's self-contained static HTML (≈ 2–3 MB; opens from file://) to
    ``path``. Returns the path."""
    visualizer.StopRecording()
    visualizer.PublishRecording()
    path = Path(path)
    atomic_write_text(path, meshcat.StaticHtml())
    return path
