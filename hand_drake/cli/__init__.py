"""The ``hand-drake`` command line.

Each subcommand lives in its own module ``hand_drake.cli.<name>`` and defines
``add_arguments(parser)`` and ``run(args) -> int``. Bad input (an
:class:`~hand_drake.errors.InputError` or an argparse error) prints one line on stderr
and exits with status 2, never a traceback.
"""

import argparse
import importlib
import importlib.util
import sys

from hand_drake.errors import InputError

# name -> one-line help. Modules are imported only when their subcommand runs, so that
# e.g. `hand-drake planar` never imports pydrake.
SUBCOMMANDS = {
    "arm": "move the PUMA 560 between named poses or to a joint vector",
    "hand": "close the UPenn Hand on an object (breakaway demo)",
    "grasp": "run a coordinated PUMA + UPenn Hand grasp (Fig. 20 program)",
    "bench": "the station live in Meshcat: issue its primitives one at a time from buttons",
    "planar": "chapter-5 planar grasp analysis of a polygon",
    "closure": "form/force closure test of planar contacts",
    "campaign": "run many grasp trials (locally or on Dask)",
    "objects": "list the objects that can be grasped (the catalogue's and a scenario's own)",
    "diagrams": "render the station diagrams into diagrams/",
}


class _OneLineArgumentParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _available():
    names = {}
    for name, help_text in SUBCOMMANDS.items():
        if importlib.util.find_spec(f"hand_drake.cli.{name}") is not None:
            names[name] = help_text
    return names


def build_parser():
    parser = _OneLineArgumentParser(prog="hand-drake", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineArgumentParser)
    for name, help_text in _available().items():
        module = importlib.import_module(f"hand_drake.cli.{name}")
        module.add_arguments(sub.add_parser(name, help=help_text, description=help_text))
    return parser


def main(argv=None) -> int:
    # Only the chosen subcommand's module is imported with its dependencies; the others
    # declare their arguments without heavy imports at module level.
    parser = build_parser()
    args = parser.parse_args(argv)
    module = importlib.import_module(f"hand_drake.cli.{args.command}")
    try:
        return int(module.run(args) or 0)
    except InputError as e:
        sys.stderr.write(f"hand-drake {args.command}: error: {e}\n")
        return 2
    except FileNotFoundError as e:
        sys.stderr.write(f"hand-drake {args.command}: error: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"hand-drake {args.command}: interrupted\n")
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
