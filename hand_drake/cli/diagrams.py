"""``hand-drake diagrams``: regenerate the station and program diagrams (Graphviz)."""

from __future__ import annotations

from hand_drake.errors import InputError

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser):
    parser.add_argument("--out", default=None, help="output directory (default: ./diagrams, the repository's when run from its root)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if a checked-in .dot differs from the code")


def run(args) -> int:
    from pathlib import Path

    from hand_drake.station.diagrams import DIAGRAMS_DIR, expected_diagrams, write_diagrams

    out = Path(args.out) if args.out else DIAGRAMS_DIR
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {str(out)!r} is not a directory")
    if args.check:
        stale = [name for name, text in expected_diagrams().items()
                 if not (out / name).is_file() or (out / name).read_text() != text]
        for name in stale:
            print(f"stale: {out / name}")
        return 1 if stale else 0
    for path in write_diagrams(out):
        print(f"wrote {path}")
    return 0
