"""Speed on the user's own deck (issue 25): the IEA-15 VolturnUS-S OpenFAST v5 variant
``t_hydro_moor_noaero`` (``../shared/data/openfast-v5.0.0-volturnus/mkcase.py``: ElastoDyn
six platform DOFs, HydroDyn potential flow with PtfmYMod 1, NExctnHdg 36, convolution
radiation over RdtnTMax 60 s, MoorDyn with the deck's chains at dtM 0.001 s, regular
wave, DT 0.025 s, 600 s), imported as a user would (``fowtbench import-openfast``,
defaults: MoorDyn; and ``--mooring catenary``).

    python verification/benchmarks/deck_iea15.py realtime [--tmax 600] [--repeats 2]
    python verification/benchmarks/deck_iea15.py profile [--tmax 60] [--model kane-exact] [--mooring moordyn]
    python verification/benchmarks/deck_iea15.py scaling [--tmax 3600] [--block 300] [--mooring catenary]
    python verification/benchmarks/deck_iea15.py compare NEW.csv REFERENCE.csv

``realtime``: each configuration (kane-exact + MoorDyn, exudyn + MoorDyn, kane-exact +
catenary) is run as a user runs it (``fowtbench run CASE --model M --out DIR``: a fresh
process, imports, numba cache, model build, MoorDyn's initial condition, the stepping,
the .csv/.out files and the plot), alternating, ``--repeats`` times; figures are the CPU
time of that process (``time.process_time``) and its parts. ``profile``: cProfile (CPU
clock) of one such run in this process, each function's own time attributed to the
issue's buckets (a numpy / builtin call counts for the project function that called it),
the top calls, and how many times per step each module's ``calc_output`` /
``update_states`` and MoorDyn's ``Step`` are called. ``scaling``: CPU ms per step in
blocks of ``--block`` simulated seconds of one long run (flat = no cost growing with
time). ``compare``: normalised RMS difference of every channel of two runs (see
:func:`nrms`). Every figure is printed with the load average; JSON beside this script
(``deck_iea15_<mode>.json``). Where `--src DIR` is given, that checkout's fowtbench is
measured (e.g. a copy of main before a change, for alternating A/B runs).
"""
from __future__ import annotations

import argparse
import cProfile
import json
import os
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
MKCASE = (ROOT / ".." / "shared" / "data" / "openfast-v5.0.0-volturnus" / "mkcase.py").resolve()
DECK_CASE = "t_hydro_moor_noaero"
FST = "IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi.fst"
CONFIGS = {  # name -> (mooring of the import, model)
    "kane-exact+moordyn": ("moordyn", "kane-exact"),
    "exudyn+moordyn": ("moordyn", "exudyn"),
    "kane-exact+catenary": ("catenary", "kane-exact"),
}
#: OpenFAST's figures on this deck (issue 25: same machine kind, CPU s for 600 s)
OPENFAST = {"OpenFAST v5.0.0": 600 / 331.0, "OpenFAST v4.2.1 (v4.1-format deck)": 600 / 99.0}


def _src_path(src: str | None) -> str:
    return str(Path(src).resolve()) if src else str(ROOT)


def load_average() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def make_cases(work: Path, src: str | None = None) -> dict[str, Path]:
    """The deck made by mkcase.py and imported with ``fowtbench import-openfast`` (defaults,
    and ``--mooring catenary``): {mooring: case file}."""
    deck = work / "deck"
    if not (deck / FST).exists():
        subprocess.run([sys.executable, str(MKCASE), DECK_CASE, str(deck)], check=True, stdout=subprocess.DEVNULL)
    out = {}
    for mooring in ("moordyn", "catenary"):
        case = work / f"iea15_{DECK_CASE}_{mooring}.toml"
        if not case.exists():
            extra = [] if mooring == "moordyn" else ["--mooring", "catenary"]
            _fowtbench(src, "import-openfast", str(deck / FST), "--out", str(case), "--no-periods", *extra)
        out[mooring] = case
    return out


def _fowtbench(src, *args, capture=False):
    env = {**os.environ, "PYTHONPATH": _src_path(src)}
    return subprocess.run([sys.executable, "-m", "fowtbench.cli", *args], check=True, env=env,
                          stdout=subprocess.PIPE if capture else subprocess.DEVNULL, text=True)


def _run_model():
    """The one dispatch point of a run in the measured checkout (``fowtbench.api.simulate``;
    ``fowtbench.cli.run_model`` in checkouts before the API stood on its own)."""
    try:
        from fowtbench.api import simulate
    except ImportError:
        from fowtbench.cli import run_model as simulate
    return simulate


# ----------------------------------------------------------------------------- realtime
def _child(case: str, model: str, tmax: float, out: str) -> None:
    """One user run in this (fresh) process; prints its CPU split as JSON."""
    t_start = time.process_time()  # the interpreter's start-up is before this
    from fowtbench.case import load_case
    from fowtbench.results import plot_platform

    run_model = _run_model()
    c = load_case(case)
    t0 = time.process_time()
    ts = run_model(c, model, tmax=tmax, out_dir=out, progress=False)
    t1 = time.process_time()
    plot_platform(ts, Path(out) / f"{c.stem}.{model}.png", title=c.name)
    t2 = time.process_time()
    T = float(ts.time[-1])
    print(json.dumps({"simulated_s": T, "cpu_total_s": t2, "cpu_imports_and_case_s": t0,
                      "cpu_interpreter_start_s": t_start, "cpu_run_s": t1 - t0, "cpu_plot_s": t2 - t1,
                      "rows": int(len(ts.time))}))


def realtime(args) -> dict:
    work = Path(args.work or tempfile.mkdtemp(prefix="deck_iea15_"))
    cases = make_cases(work, args.src)
    names = [n for n in CONFIGS if n in args.configs.split(",")]
    runs = {n: [] for n in names}
    for rep in range(args.repeats):
        for n in names:  # alternating: one of each, then again
            mooring, model = CONFIGS[n]
            load0 = load_average()
            env = {**os.environ, "PYTHONPATH": _src_path(args.src)}
            r = subprocess.run([sys.executable, __file__, "_child", str(cases[mooring]), model, str(args.tmax),
                                str(work / "out")], check=True, env=env, stdout=subprocess.PIPE, text=True)
            d = json.loads(r.stdout.strip().splitlines()[-1])
            d["realtime_cpu"] = d["simulated_s"] / d["cpu_total_s"]
            d["realtime_cpu_stepping"] = d["simulated_s"] / d["cpu_run_s"]
            d["loadavg_before"], d["loadavg_after"] = load0, load_average()
            runs[n].append(d)
            print(f"{n:22s} repeat {rep + 1}: {d['simulated_s']:.0f} s simulated in {d['cpu_total_s']:.1f} CPU s "
                  f"-> x{d['realtime_cpu']:.1f} (run alone x{d['realtime_cpu_stepping']:.1f}; imports+case "
                  f"{d['cpu_imports_and_case_s']:.1f} s, plot {d['cpu_plot_s']:.1f} s); load {load0} -> "
                  f"{d['loadavg_after']}", flush=True)
    print("\nOpenFAST on the same deck (issue 25): " + ", ".join(f"{k} x{v:.1f}" for k, v in OPENFAST.items()))
    return {"configs": runs, "openfast_realtime_cpu": OPENFAST, "tmax": args.tmax}


# ----------------------------------------------------------------------------- profile
#: bucket of a project function, by file (first match) - the issue's categories
BUCKETS = [
    ("MoorDyn C++ (cmoordyn)", lambda f, n: "cmoordyn" in n or "moordyn/__init__" in f),
    ("MoorDyn adapter (Python)", lambda f, n: f.endswith("mooring/moordyn_module.py")),
    ("mooring layout, catenary lines", lambda f, n: "/mooring/" in f),
    ("hydro excitation interpolation (NExctnHdg)", lambda f, n: f.endswith("hydro/excitation.py")),
    ("hydro radiation memory (RdtnTMax window)", lambda f, n: f.endswith("hydro/radiation.py")),
    ("hydro facade (hydrostatics, additional loads, rotation, channels)", lambda f, n: "/hydro/" in f),
    ("Kane EoM, kinematics, solve", lambda f, n: "/kane/" in f and not f.endswith(("simulate.py", "integrate.py"))),
    ("Exudyn solver and its user functions", lambda f, n: "/exudyn_model/" in f or "/exudyn/" in f
     or "exudyn.exudynCPP" in n),
    ("integrator and driver loop", lambda f, n: f.endswith(("kane/simulate.py", "kane/integrate.py"))),
    ("output writing (.csv, .out)", lambda f, n: f.endswith("fowtbench/results.py") and "plot" not in n),
    ("plotting", lambda f, n: "matplotlib" in f or "plot_platform" in n),
    ("module framework (sum_loads, motion records)", lambda f, n: f.endswith(("fowtbench/modules.py",
                                                                             "fowtbench/frames.py"))),
]
OTHER = "Python overhead elsewhere (imports, case, tqdm, ...)"


def _bucket_of(func) -> str | None:
    f, _, n = func
    for name, test in BUCKETS:
        if test(f, n):
            return name
    return None


def attribute(stats: pstats.Stats) -> dict[str, float]:
    """Own time of every function, put in the bucket of the nearest project function up
    the call graph (a numpy or builtin call counts for its caller, split by the callers'
    shares of its time)."""
    raw = stats.stats  # func -> (cc, nc, tt, ct, callers{func: (cc, nc, tt, ct)})
    memo: dict = {}

    def shares(func, depth=0) -> dict[str, float]:
        if func in memo:
            return memo[func]
        b = _bucket_of(func)
        if b is not None:
            memo[func] = {b: 1.0}
            return memo[func]
        memo[func] = {OTHER: 1.0}  # guards recursion
        callers = raw[func][4] if func in raw else {}
        tot = sum(v[2] for v in callers.values())
        if depth > 40 or not callers or tot <= 0:
            return memo[func]
        out: dict[str, float] = {}
        for c, v in callers.items():
            for k, s in shares(c, depth + 1).items():
                out[k] = out.get(k, 0.0) + s * v[2] / tot
        memo[func] = out
        return out

    acc: dict[str, float] = {}
    for func, (_, _, tt, _, _) in raw.items():
        for k, s in shares(func).items():
            acc[k] = acc.get(k, 0.0) + tt * s
    return dict(sorted(acc.items(), key=lambda kv: -kv[1]))


class Counter:
    """Wraps callables to count their calls (per step of the run)."""

    def __init__(self):
        self.n: dict[str, int] = {}

    def wrap(self, label, fn):
        def counted(*a, **k):
            self.n[label] = self.n.get(label, 0) + 1
            return fn(*a, **k)

        return counted


def count_calls(case, model: str, tmax: float) -> dict:
    """Calls per step of each module's calc_output / update_states and of MoorDyn's Step."""
    import moordyn

    from fowtbench.case import load_modules

    cnt = Counter()
    step = moordyn.Step
    moordyn.Step = cnt.wrap("MoorDyn Step", step)
    try:
        if model.startswith("kane-"):
            from fowtbench.kane.simulate import build_model, simulate

            m = build_model(case, model.split("-")[1])
            mods = m.modules
        else:
            mods = load_modules(case)
        for mod in mods:
            name = type(mod).__name__
            mod.calc_output = cnt.wrap(f"{name}.calc_output", mod.calc_output)
            mod.update_states = cnt.wrap(f"{name}.update_states", mod.update_states)
        if model.startswith("kane-"):
            ts = simulate(case, model.split("-")[1], tmax=tmax, progress=False, model=m)
        else:
            from fowtbench.exudyn_model import simulate as exu

            ts = exu(case, tmax=tmax, progress=False, modules=mods)
    finally:
        moordyn.Step = step
    steps = len(ts.time) - 1
    return {k: v / steps for k, v in sorted(cnt.n.items())}


def profile(args) -> dict:
    sys.path.insert(0, _src_path(args.src))
    from fowtbench.case import load_case
    from fowtbench.results import plot_platform

    run_model = _run_model()

    work = Path(args.work or tempfile.mkdtemp(prefix="deck_iea15_"))
    cases = make_cases(work, args.src)
    case = load_case(cases[args.mooring])
    run_model(case, args.model, tmax=1.0, progress=False)  # numba cache, imports
    load0 = load_average()
    pr = cProfile.Profile(time.process_time)
    c0 = time.process_time()
    pr.enable()
    ts = run_model(case, args.model, tmax=args.tmax, out_dir=work / "prof", progress=False)
    plot_platform(ts, work / "prof" / "p.png")
    pr.disable()
    cpu = time.process_time() - c0
    st = pstats.Stats(pr)
    buckets = attribute(st)
    tot = sum(buckets.values())
    steps = int(round(args.tmax / case.simulation.dt))
    print(f"\nprofile: {args.model}, mooring {args.mooring}, {args.tmax:g} s = {steps} steps of "
          f"{case.simulation.dt:g} s; CPU {cpu:.2f} s under cProfile; load average {load0} -> {load_average()}")
    print(f"{'share':>6s} {'ms/step':>8s}  bucket")
    for k, v in buckets.items():
        print(f"{100 * v / tot:5.1f}% {1e3 * v / steps:8.3f}  {k}")
    print("\ntop calls by own time:")
    st.sort_stats("tottime").print_stats(args.top)
    calls = count_calls(case, args.model, min(args.tmax, 20.0))
    print("calls per step (20 s run):")
    for k, v in calls.items():
        print(f"  {v:6.3f}  {k}")
    top = sorted(st.stats.items(), key=lambda kv: -kv[1][2])[: args.top]
    return {"model": args.model, "mooring": args.mooring, "tmax": args.tmax, "steps": steps,
            "cpu_s_profiled": cpu, "loadavg": load0,
            "buckets_ms_per_step": {k: 1e3 * v / steps for k, v in buckets.items()},
            "buckets_share": {k: v / tot for k, v in buckets.items()},
            "top_calls": [{"function": f"{Path(f[0]).name}:{f[1]}({f[2]})", "calls": v[1], "own_s": v[2],
                           "cum_s": v[3]} for f, v in top],
            "calls_per_step": calls}


# ----------------------------------------------------------------------------- scaling
def scaling(args) -> dict:
    """CPU ms per step in blocks of one long run (the driver's per-step loop is timed from
    outside through the output writer: each written row is one step)."""
    sys.path.insert(0, _src_path(args.src))
    from fowtbench import results
    from fowtbench.case import load_case

    run_model = _run_model()

    work = Path(args.work or tempfile.mkdtemp(prefix="deck_iea15_"))
    case = load_case(make_cases(work, args.src)[args.mooring])
    h = case.simulation.dt
    per_block = int(round(args.block / h))
    marks: list[float] = []
    write = results.StreamWriter.write

    def timed(self, row):
        if self._n % per_block == 0:
            marks.append(time.process_time())
        return write(self, row)

    run_model(case, args.model, tmax=1.0, progress=False)
    load0 = load_average()
    results.StreamWriter.write = timed
    try:
        run_model(case, args.model, tmax=args.tmax, progress=False)
    finally:
        results.StreamWriter.write = write
    ms = [1e3 * (b - a) / per_block for a, b in zip(marks[:-1], marks[1:])]
    print(f"scaling: {args.model}, mooring {args.mooring}, {args.tmax:g} s, blocks of {args.block:g} s; "
          f"load average {load0} -> {load_average()}")
    for k, v in enumerate(ms):
        print(f"  {k * args.block:7.0f}-{(k + 1) * args.block:7.0f} s: {v:.3f} ms/step (x{h / (v * 1e-3):.1f})")
    spread = (max(ms) - min(ms)) / (sum(ms) / len(ms)) if ms else float("nan")
    print(f"  spread (max - min) / mean = {100 * spread:.1f} %; last / first block = {ms[-1] / ms[0]:.3f}")
    return {"model": args.model, "mooring": args.mooring, "tmax": args.tmax, "block_s": args.block,
            "ms_per_step": ms, "loadavg": load0, "last_over_first": ms[-1] / ms[0]}


# ----------------------------------------------------------------------------- compare
def _read_csv(path):
    import numpy as np

    with open(path) as f:
        names, units = f.readline().strip().split(","), f.readline().strip().split(",")
    return names, units, np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)


def nrms(new: str, ref: str, floor: float = 1e-3) -> dict:
    """Per channel RMS(new - ref) / max(RMS(ref), floor x the largest RMS among the
    reference's channels of the same unit): a channel that is round-off noise in a
    symmetric case (sway, roll, yaw ~1e-13 under a head sea) is measured against its
    physical scale (surge, pitch), not against its own noise. Time must match."""
    import numpy as np

    na, ua, a = _read_csv(new)
    nb, ub, b = _read_csv(ref)
    if na != nb or len(a) != len(b) or not np.allclose(a[:, 0], b[:, 0], rtol=0, atol=1e-9):
        raise SystemExit(f"{new} and {ref} do not have the same channels and times")
    rms = np.sqrt(np.mean(b ** 2, axis=0))
    scale = {u: max(rms[k] for k in range(len(nb)) if ub[k] == u) for u in set(ub)}
    den = np.maximum(rms, [floor * scale[u] for u in ub])
    d = np.sqrt(np.mean((a - b) ** 2, axis=0))
    out = {c: float(d[k] / den[k]) if den[k] > 0 else (0.0 if d[k] == 0 else float("inf"))
           for k, c in enumerate(nb) if c != "Time"}
    return dict(sorted(out.items(), key=lambda kv: -kv[1]))


def compare(args) -> dict:
    res = nrms(args.files[0], args.files[1])
    worst = list(res.items())
    motion = {k: v for k, v in res.items() if k.startswith("Ptfm") and k[4:6] not in ("TA", "RA")}
    print(f"nRMS of {args.files[0]} against {args.files[1]}: max {worst[0][1]:.3e} ({worst[0][0]}); platform "
          f"displacements and velocities max {max(motion.values()):.3e}")
    for k, v in worst[: args.top]:
        print(f"  {v:.3e}  {k}")
    return {"new": args.files[0], "reference": args.files[1], "nrms": res}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "_child":
        _child(argv[1], argv[2], float(argv[3]), argv[4])
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mode", choices=("realtime", "profile", "scaling", "compare"))
    ap.add_argument("files", nargs="*", help="compare: NEW.csv REFERENCE.csv")
    ap.add_argument("--tmax", type=float, default=None)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--configs", default=",".join(CONFIGS))
    ap.add_argument("--model", default="kane-exact")
    ap.add_argument("--mooring", default="moordyn", choices=("moordyn", "catenary"))
    ap.add_argument("--block", type=float, default=300.0)
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--src", default=None, help="fowtbench checkout to measure (default: this one)")
    ap.add_argument("--work", default=None, help="folder for the deck, cases and outputs (default: a temp dir)")
    ap.add_argument("--json", default=None, help="write the figures here (default: beside this script)")
    a = ap.parse_args(argv)
    a.tmax = a.tmax or {"realtime": 600.0, "profile": 60.0, "scaling": 3600.0, "compare": 0.0}[a.mode]
    data = {"realtime": realtime, "profile": profile, "scaling": scaling, "compare": compare}[a.mode](a)
    data = {"benchmark": f"deck_iea15 {a.mode}", "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
            "cpus": os.cpu_count(), "loadavg_end": load_average(), "src": _src_path(a.src), **data}
    path = Path(a.json) if a.json else HERE / f"deck_iea15_{a.mode}.json"
    path.write_text(json.dumps(data, indent=1, default=float))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
