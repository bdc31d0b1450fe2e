"""The Meshcat arguments every live CLI shares: ``--host ADDRESS`` (where the viewer listens).

Not a subcommand (``SUBCOMMANDS`` in ``hand_drake/cli/__init__.py`` does not list it).
"""

from __future__ import annotations

from hand_drake.visualization import DEFAULT_MESHCAT_HOST


def add_host_argument(parser):
    parser.add_argument("--host", default=DEFAULT_MESHCAT_HOST, metavar="ADDRESS",
                        help="address Meshcat listens on (default localhost: this machine only; 0.0.0.0 or '*' "
                             "serves every interface, with a warning)")
