"""Where trambogie keeps its disk caches: one root directory, one subfolder per kind.

The root is ``$TRAMBOGIE_CACHE_DIR`` or, when the variable is unset, ``~/.cache/trambogie``.
Setting it to an empty string disables every disk cache (tables are then rebuilt once per
process and kept in memory only).  The variable is read at each use, not at import, so a
test or a script may change it at run time.  Kinds (subfolders of the root):

- ``contact``: contact-geometry tables of :mod:`trambogie.contact.wheel` (also those of
  the detailed bogie model, which uses that library's tables,
  :mod:`trambogie.bogie.contact_force`).

Every cache file's name carries a hash of what it depends on (profiles, grid and the code
that computes it), so stale files are never read; deleting the folder is always safe.
numba's compiled kernels are cached by numba itself (``NUMBA_CACHE_DIR``), not here.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

ENV_VAR = "TRAMBOGIE_CACHE_DIR"
KINDS = ("contact",)
_OBSOLETE_ENV_VAR = "TRAMBOGIE_CACHE"  # the bogie tables' former variable: now only warned about


def cache_root() -> Path | None:
    """Root of the disk caches (module docstring); None when caching is disabled."""
    if _OBSOLETE_ENV_VAR in os.environ:
        warnings.warn(f"{_OBSOLETE_ENV_VAR} is no longer read; set {ENV_VAR} (the root of all "
                      f"trambogie caches) instead", stacklevel=2)
    env = os.environ.get(ENV_VAR)
    if env is not None:
        return Path(env).expanduser() if env else None
    return Path.home() / ".cache" / "trambogie"


def cache_dir(kind: str) -> Path | None:
    """Folder of one kind of cache file (``contact``); None when disabled."""
    if kind not in KINDS:
        raise ValueError(f"cache kind {kind!r} must be one of {', '.join(KINDS)}")
    root = cache_root()
    return None if root is None else root / kind
