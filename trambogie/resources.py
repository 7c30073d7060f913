"""The data shipped with trambogie, found by name as well as by path.

Layout (package data of the wheel, read through :mod:`importlib.resources`, so that an
installed package finds its defaults without a source tree)::

    trambogie/data/models/*.toml       parameter sets (minimal_baseline, tram_bogie_generic)
    trambogie/data/scenarios/*.toml    runnable scenarios; their ``model = "../models/…"``
                                       and ``extends = "…"`` are relative to the file
    trambogie/data/sweeps/*.toml       sweep files (operating maps); ``base = "../scenarios/…"``
    trambogie/data/profiles/*.prw|prr  wheel and rail profiles (README.md there: dimensions,
                                       sources and licences)

One rule for every command argument that names such a file (:func:`locate`, :func:`find`): an existing
file wins (relative to the working directory, or to ``base``); otherwise a bare name,
without directory part, with or without its extension, is looked up among the shipped
items of that kind (``trambogie run curve_entry_r25_4ms``, ``--model tram_bogie_generic``,
``--wheel MBench_S1002_v3.prw``).  ``trambogie list`` shows what is shipped.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

KINDS: dict[str, tuple[str, ...]] = {
    "models": (".toml",),
    "scenarios": (".toml",),
    "sweeps": (".toml",),
    "profiles": (".prw", ".prr"),
}
_SINGULAR = {"models": "model file", "scenarios": "scenario", "sweeps": "sweep file",
             "profiles": "profile"}


def data_root() -> Path:
    """Directory ``trambogie/data`` of the imported package [a real directory]."""
    root = importlib.resources.files("trambogie") / "data"
    if not isinstance(root, Path):  # a zipped install: its files cannot be handed to readers
        raise RuntimeError("trambogie's data files are inside an archive; install it unzipped")
    return root


def data_dir(kind: str) -> Path:
    """Folder of the shipped items of ``kind`` ("models", "scenarios" or "profiles")."""
    if kind not in KINDS:
        raise ValueError(f"unknown kind of data {kind!r}; one of {', '.join(KINDS)}")
    return data_root() / kind


def shipped(kind: str) -> list[Path]:
    """The shipped files of ``kind``, sorted by name."""
    return sorted(p for p in data_dir(kind).iterdir()
                  if p.is_file() and p.suffix.lower() in KINDS[kind])


def names(kind: str) -> list[str]:
    """Names by which the shipped items of ``kind`` are addressed (profiles with extension,
    since it tells wheel from rail)."""
    return [p.name if kind == "profiles" else p.stem for p in shipped(kind)]


def shipped_file(kind: str, name: str) -> Path | None:
    """The shipped file called ``name`` (with or without its extension), or None."""
    for path in shipped(kind):
        if name in (path.name, path.stem):
            return path
    return None


def locate(kind: str, spec: str | Path, base: Path | None = None) -> Path:
    """The file a command argument ``spec`` stands for (module docstring), never raising.

    Parameters
    ----------
    kind : "models", "scenarios" or "profiles".
    spec : a path, or the name of a shipped item.
    base : directory a relative path is taken from (default: the working directory).

    Returns
    -------
    The existing file or directory, else the shipped item of that name, else the path as
    given (against ``base``), for the caller to report as not found.
    """
    path = Path(spec)
    candidate = path if base is None or path.is_absolute() else base / path
    if candidate.exists() or len(path.parts) != 1:
        return candidate
    hit = shipped_file(kind, path.name)
    return candidate if hit is None else hit


def find(kind: str, spec: str | Path, base: Path | None = None) -> Path:
    """As :func:`locate`, but a missing file raises ParameterError (naming ``spec``, where
    it looked and the shipped names of ``kind``)."""
    path = locate(kind, spec, base)
    if not path.exists():
        from trambogie.params import ParameterError  # here: params imports this module

        raise ParameterError(
            f"{spec}: file not found (looked at {path}), and no shipped {_SINGULAR[kind]} of "
            f"that name (shipped: {', '.join(names(kind))}; `trambogie list {kind}`)")
    return path
