"""``trambogie list [scenarios|models|profiles] [--json]``: the data shipped with the package.

Every item listed can be given by its name wherever a command takes such a file
(``trambogie run curve_entry_r25_4ms``, ``--model tram_bogie_generic``, ``--wheel
MBench_S1002_v3.prw``); the path shown is the file itself, to copy and edit
(:mod:`trambogie.resources`).
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

from trambogie import resources
from trambogie.commands.common import add_json_option, print_json

_COMMENT_RE = re.compile(r"^\s*comment\s*=\s*'([^']*)'", re.IGNORECASE)


def register(sub) -> None:
    p = sub.add_parser("list", help="list the shipped scenarios, model files and profiles",
                       description="List the scenarios, model files and wheel/rail profiles "
                                   "shipped with trambogie: name (usable in place of a "
                                   "path), description and file.")
    p.add_argument("kind", nargs="?", choices=tuple(resources.KINDS), default=None,
                   help="only this kind (default: all)")
    add_json_option(p)
    p.set_defaults(func=run)


def describe(kind: str, path: Path) -> str:
    """One line about a shipped file: a scenario's or sweep file's ``description``, a model
    file's first comment line, a SIMPACK profile's ``comment``."""
    text = path.read_text(encoding="utf-8", errors="replace")
    if kind in ("scenarios", "sweeps"):
        data = tomllib.loads(text)
        return str(data.get("description", f"variant of {data.get('extends', '?')}"))
    if kind == "models":  # the first sentence of the header comment
        header = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            header.append(line.lstrip("# ").strip())
        return re.split(r"(?<=[.:])\s", " ".join(header), maxsplit=1)[0].rstrip(".:")
    match = next(filter(None, map(_COMMENT_RE.match, text.splitlines())), None)
    return match.group(1) if match else ""


def listing(kinds: tuple[str, ...]) -> dict[str, list[dict[str, str]]]:
    """{kind: [{name, description, path}]} of the shipped files of ``kinds``."""
    return {kind: [{"name": name, "description": describe(kind, path), "path": str(path)}
                   for name, path in zip(resources.names(kind), resources.shipped(kind),
                                         strict=True)]
            for kind in kinds}


def run(args) -> int:
    kinds = (args.kind,) if args.kind else tuple(resources.KINDS)
    items = listing(kinds)
    if args.json:
        print_json(items)
        return 0
    for kind, rows in items.items():
        print(f"{kind} ({resources.data_dir(kind)}):")
        width = max((len(r["name"]) for r in rows), default=0)
        for r in rows:
            print(f"  {r['name']:{width}s}  {r['description']}")
    return 0
