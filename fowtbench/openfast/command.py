"""``fowtbench import-openfast MODEL.fst --out CASE.toml`` (registered in
:data:`fowtbench.cli.COMMANDS`)."""
from __future__ import annotations

import argparse
import warnings


def add_import_openfast(p: argparse.ArgumentParser) -> None:
    p.add_argument("fst", help="OpenFAST main input file (.fst) of any input-format version")
    p.add_argument("--out", required=True, help="case file to write (TOML)")
    p.add_argument("--hydro", choices=("auto", "potential", "linear"), default="auto",
                   help="potential: [hydro] with the WAMIT files and [waves]; linear: [linear_hydro] (default auto)")
    p.add_argument("--mooring", choices=("auto", "moordyn", "catenary", "linear"), default="auto",
                   help="MoorDyn lines, quasi-static catenary lines, or their linearisation (default auto = moordyn)")
    p.add_argument("--structure", choices=("rigid", "flexible"), default="rigid",
                   help="rigid: whole system as the rigid [platform]; flexible: [platform] + [turbine] (tower modes)")
    p.add_argument("--wave-record", default=None, metavar="RUN.out",
                   help="OpenFAST output of this deck whose Wave1Elev gives the regular wave's phase (default: "
                        "SeaState's phase derived from WaveSeed)")
    p.add_argument("--no-openfast-io", action="store_true", help="read with the keyword reader only")
    p.add_argument("--no-periods", action="store_true",
                   help="do not report the linearised natural periods of the imported case (fowtbench linearize, "
                        "with radiation states when it has potential flow)")
    p.set_defaults(func=_cmd)


def _cmd(args) -> int:
    from .importer import OpenFASTImportWarning, import_openfast_full

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", OpenFASTImportWarning)
        res = import_openfast_full(args.fst, args.out, hydro=args.hydro, mooring=args.mooring,
                                   structure=args.structure, use_openfast_io=not args.no_openfast_io,
                                   wave_record=args.wave_record)
    d = res.deck
    print(f"read {d.path.name}: OpenFAST input format {d.format} "
          f"({', '.join(f'{k} {v}' for k, v in d.formats.items())})")
    for mod, rdr in d.readers.items():
        print(f"  {mod}: {rdr}")
    for n in d.notes:
        print(f"  note: {n}")
    m = res.mass.total
    print("ElastoDyn mass model: " + ", ".join(f"{k} {v:.6g}" for k, v in res.mass.summary().items()))
    print(f"whole system: mass {m.mass:.6g} kg, CM ({m.cm[0]:.4g}, {m.cm[1]:.4g}, {m.cm[2]:.4g}) m, inertia about "
          f"the CM diag ({m.inertia[0, 0]:.5g}, {m.inertia[1, 1]:.5g}, {m.inertia[2, 2]:.5g}) kg m^2")
    if res.unsupported:
        print("not represented in the case:")
        for u in res.unsupported:
            print(f"  - {u}")
    for w in caught:
        if not issubclass(w.category, OpenFASTImportWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    print(f"wrote {res.path}")
    if not args.no_periods:
        from ..case import load_case
        from ..kane.linearize import linearisation

        case = load_case(res.path)
        rad = case.section("hydro") is not None
        try:
            lin = linearisation(case, "exact", radiation_states=rad)
        except ValueError as exc:
            print(f"no linearised periods: {exc}")
            return 0
        print("linearised natural periods (fowtbench linearize" + (" --radiation-states" if rad else "")
              + ", about the still-water equilibrium):")
        for m in sorted(lin.modes, key=lambda m: m.frequency_hz):
            print(f"  {m.dof:6s} {1 / m.frequency_hz:9.2f} s  {m.frequency_hz:8.5f} Hz  zeta {m.damping_ratio:.4f}")
    return 0
