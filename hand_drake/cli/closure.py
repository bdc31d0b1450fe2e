"""``hand-drake closure``: form/force closure and Ferrari–Canny ε of planar contacts.

``--contacts FILE.json`` holds one problem or a list of them::

    {"contacts": [{"p": [x, y], "n": [nx, ny]}, ...], "mu": 0.0, "origin": [x, y], "torque_scale": L}

p in m; n the direction the contact pushes the object (any non-zero length); ``mu`` ≥ 0
(default 0: form closure); ``origin`` (m, default [0, 0]) and ``torque_scale`` (m, > 0,
default the largest distance of a contact from the origin) define ε (conventions in
:mod:`hand_drake.planar.closure`). The answer is ``{"closure": bool, "epsilon": float,
"rank": int}``, or a list of them for a list.
"""

from hand_drake.errors import InputError, require_finite_in_range

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.

_KEYS = {"contacts", "mu", "origin", "torque_scale"}


def add_arguments(parser):
    parser.add_argument("--contacts", metavar="FILE", required=True, help="JSON file of contacts (see above)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")


def _pair(value, what):
    if not isinstance(value, list) or len(value) != 2:
        raise InputError(f"{what} must be a list of two numbers, got {value!r}")
    return [require_finite_in_range(f"{what}[{k}]", v) for k, v in enumerate(value)]


def parse_problem(obj, label: str):
    """Validated (points, normals, mu, origin, torque_scale) of one problem object."""
    import math

    if not isinstance(obj, dict):
        raise InputError(f"{label} must be an object with a \"contacts\" list")
    unknown = sorted(set(obj) - _KEYS)
    if unknown:
        raise InputError(f"{label}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(_KEYS))}")
    contacts = obj.get("contacts")
    if not isinstance(contacts, list) or not contacts:
        raise InputError(f"{label}: \"contacts\" must be a non-empty list of {{\"p\": [x, y], \"n\": [nx, ny]}}")
    points, normals = [], []
    for k, c in enumerate(contacts):
        if not isinstance(c, dict) or set(c) != {"p", "n"}:
            raise InputError(f"{label}: contact {k} must be an object with exactly the keys \"p\" and \"n\"")
        points.append(_pair(c["p"], f"{label}: contact {k} p"))
        n = _pair(c["n"], f"{label}: contact {k} n")
        if math.hypot(*n) < 1e-12:
            raise InputError(f"{label}: contact {k} n must have non-zero length, got {n}")
        normals.append(n)
    mu = require_finite_in_range(f"{label}: mu", obj.get("mu", 0.0), 0.0, None)
    origin = _pair(obj.get("origin", [0.0, 0.0]), f"{label}: origin")
    if "torque_scale" in obj:
        scale = require_finite_in_range(f"{label}: torque_scale", obj["torque_scale"], 0.0, None, unit="m")
    else:
        scale = max(math.hypot(p[0] - origin[0], p[1] - origin[1]) for p in points)
    if scale <= 0.0:
        raise InputError(f"{label}: torque_scale must be > 0 m (give it when every contact is at the origin)")
    return points, normals, mu, origin, scale


def run(args) -> int:
    import json
    from pathlib import Path

    from hand_drake.planar.closure import analyze_contacts

    path = Path(args.contacts)
    if not path.is_file():
        raise FileNotFoundError(f"contacts file {str(path)!r} does not exist")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"contacts file {str(path)!r} is not valid JSON: {getattr(e, 'msg', e)}") from None
    many = isinstance(data, list)
    items = data if many else [data]
    if many and not items:
        raise InputError(f"contacts file {str(path)!r} holds an empty list")
    problems = [parse_problem(obj, f"item {k}" if many else "contacts file") for k, obj in enumerate(items)]
    answers = []
    for points, normals, mu, origin, scale in problems:
        r = analyze_contacts(points, normals, mu, origin, scale)
        answers.append({"closure": r.closure, "epsilon": r.epsilon, "rank": r.rank})
    if args.json:
        print(json.dumps(answers if many else answers[0], indent=2, allow_nan=False))
    else:
        for k, a in enumerate(answers):
            prefix = f"item {k}: " if many else ""
            print(f"{prefix}closure: {'yes' if a['closure'] else 'no'}, epsilon = {a['epsilon']:.6g}, rank {a['rank']}")
    return 0
