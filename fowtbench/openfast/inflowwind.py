"""InflowWind input files -> the case's ``[wind]`` section.

WindType 1 (steady: ``HWindSpeed``, ``RefHt``, ``PLexp``), 2 (uniform wind file:
``Filename_Uni``, ``RefHt_Uni``, ``RefLength``) and 3 (TurbSim binary full field:
``FileName_BTS``); ``PropagationDir`` (InflowWind: meteorological, positive rotates the wind
from +X toward -Y) becomes the case's ``direction`` (toward, from +x to +y) with the opposite
sign. Other wind types and a non-zero upflow angle ``VFlowAng`` are reported, not dropped.
Reference: InflowWind user guide (OpenFAST docs, "InflowWind Input File").
"""
from __future__ import annotations

import os
from pathlib import Path

from .inputfile import InputFile

WIND_TYPES = {1: "steady", 2: "uniform", 3: "TurbSim full field", 4: "Bladed-style full field", 5: "HAWC",
              6: "user defined", 7: "native Bladed full field"}


def _rel(p: Path, base: Path) -> str:
    try:
        return os.path.relpath(p, base)
    except ValueError:
        return str(p)


def read_inflowwind(path: str | Path) -> dict:
    """The InflowWind values the workbench uses (InflowWind's key names), with ``path``."""
    f = InputFile.read(path, "InflowWind input file")
    wt = f.int("WindType")
    d: dict = {"path": f.path, "WindType": wt, "PropagationDir": f.float("PropagationDir", 0.0),
               "VFlowAng": f.float("VFlowAng", 0.0)}
    if wt == 1:
        d.update(HWindSpeed=f.float("HWindSpeed"), RefHt=f.float("RefHt"), PLexp=f.float("PLexp"))
        if d["HWindSpeed"] < 0:
            raise f.error("HWindSpeed", "must be >= 0")
        if d["RefHt"] <= 0:
            raise f.error("RefHt", "must be positive")
    elif wt == 2:
        d.update(Filename_Uni=f.path_("Filename_Uni", what="uniform wind file"), RefHt_Uni=f.float("RefHt_Uni"),
                 RefLength=f.float("RefLength"))
        if d["RefLength"] <= 0:
            raise f.error("RefLength", "must be positive")
    elif wt == 3:
        key = "FileName_BTS" if f.has("FileName_BTS") else "Filename_BTS"
        d["FileName_BTS"] = f.path_(key, what="TurbSim .bts file")
    elif wt not in WIND_TYPES:
        raise f.error("WindType", f"unknown WindType {wt}")
    return d


def wind_section(ifw: dict, base: Path) -> tuple[dict, list[str], list[str]]:
    """([wind] table, comments, unsupported) from :func:`read_inflowwind` values; file names
    relative to the case folder ``base``."""
    wt = ifw["WindType"]
    unsup: list[str] = []
    direction = -ifw["PropagationDir"]
    if ifw["VFlowAng"]:
        unsup.append(f"InflowWind VFlowAng = {ifw['VFlowAng']:g} deg (upflow) not modelled: horizontal wind")
    com = [f"InflowWind {Path(ifw['path']).name}: WindType {wt} ({WIND_TYPES.get(wt, '?')}); direction = "
           f"-PropagationDir (the case's direction is the direction the wind blows toward, +x toward +y)"]
    if wt == 1:
        t = {"type": "steady", "speed": ifw["HWindSpeed"], "reference_height": ifw["RefHt"],
             "shear_exponent": ifw["PLexp"], "direction": direction}
    elif wt == 2:
        t = {"type": "uniform", "file": _rel(ifw["Filename_Uni"], base), "reference_height": ifw["RefHt_Uni"],
             "reference_length": ifw["RefLength"], "direction": direction}
    elif wt == 3:
        t = {"type": "turbsim", "file": _rel(ifw["FileName_BTS"], base), "direction": direction}
    else:
        unsup.append(f"InflowWind WindType = {wt} ({WIND_TYPES[wt]}) not supported: no [wind] section written")
        return {}, com, unsup
    return t, com, unsup
