"""Where the DISCON library comes from.

ROSCO's wheel on the package index (``rosco`` 2.10.6) ships a Linux build of ROSCO's DISCON
library, ``rosco/lib/libdiscon.so``, with its own gfortran runtime in ``rosco.libs/``. Its
Python dependencies (WISDEM, OpenMDAO, openfast-io 5.x, which conflicts with this project's
openfast-io 4.1.2 pin) are not needed for the library, so the project installs it with
``python3 -m pip install --no-deps rosco==2.10.6`` (README, ``.ci/run``). The package is found
without importing it (importing ``rosco`` would import those dependencies).

A user's own build: ``[controller] library = "/path/to/libdiscon.so"`` (or the deck's
ServoDyn ``DLL_FileName``, resolved relative to the ServoDyn file as OpenFAST does).
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

ROSCO_PIN = "rosco==2.10.6"
ROSCO_INSTALL = f"python3 -m pip install --no-deps {ROSCO_PIN}"
#: the name a case may give instead of a path: ROSCO's library from the installed rosco package
ROSCO_NAME = "rosco"


def rosco_library() -> Path | None:
    """``rosco/lib/libdiscon.so`` of the installed rosco package, or None."""
    try:
        spec = importlib.util.find_spec("rosco")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    for d in spec.submodule_search_locations:
        lib = Path(d) / "lib" / "libdiscon.so"
        if lib.is_file():
            return lib
    return None


def resolve_library(name: str, base: Path) -> Path | None:
    """A library path from a case or deck value: ``"rosco"`` -> ROSCO's wheel library (None
    when the package is not installed); a relative path -> relative to ``base``."""
    if name == ROSCO_NAME:
        return rosco_library()
    p = Path(name).expanduser()
    return p if p.is_absolute() else (base / p)


def loadable(path: Path | None, proc_name: str = "DISCON") -> str | None:
    """None when ``path`` loads and has ``proc_name``, else the reason it does not."""
    from .bladed import ControllerError, DisconLibrary

    if path is None:
        return f"ROSCO's library is not installed ({ROSCO_INSTALL})"
    try:
        DisconLibrary(path, proc_name)
    except ControllerError as exc:
        return str(exc)
    return None
