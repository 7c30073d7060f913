"""The code version of a sweep point: a hash of the source that computes its outputs.

A stored point is reused only if it was computed by the same code.  The hash covers every
``.py`` file of the ``trambogie`` package except those that cannot change a point's
outputs: the command line (``cli.py``, ``commands/``), the figures (``viz/``) and the sweep
engine itself (:data:`ENGINE_MODULES`: scheduling, storage, parsing of the sweep file - a
change there that changes a point's parameters changes its key anyway).  Editing the
model, the contact, the minimal model or a point function therefore recomputes the map;
editing a figure does not.
"""

from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

import trambogie

PACKAGE = Path(trambogie.__file__).resolve().parent
EXCLUDED_DIRS = ("commands", "viz")
EXCLUDED_FILES = ("cli.py",)
ENGINE_MODULES = ("__init__.py", "engine.py", "store.py", "spec.py", "expressions.py",
                  "version.py", "progress.py")


def _counts(path: Path) -> bool:
    rel = path.relative_to(PACKAGE)
    if rel.parts[0] in EXCLUDED_DIRS or rel.as_posix() in EXCLUDED_FILES:
        return False
    return not (rel.parts[0] == "sweep" and rel.name in ENGINE_MODULES)


@lru_cache(maxsize=1)
def code_version() -> str:
    """``<package version>+<16 hex digits of the source hash>``."""
    h = hashlib.sha256()
    for path in sorted(p for p in PACKAGE.rglob("*.py") if _counts(p)):
        h.update(path.relative_to(PACKAGE).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return f"{trambogie.__version__}+{h.hexdigest()[:16]}"
