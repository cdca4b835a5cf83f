"""fowtbench: a workbench for floating wind turbines with large heading change.

Reproduces the formulations of Wang & Jonkman, "OpenFAST Simulation of Floating Offshore
Wind Turbines with Large Heading Change" (EERA DeepWind 2025), in a reduced Kane model
(small-angle or exact platform rotation) and an independent exact Exudyn model.

The public names (see :mod:`fowtbench.api`)::

    import fowtbench as fb
    case = fb.load("cases/nrel5mw_oc4semi.toml", {"initial.yaw": 30.0})
    run = fb.run(case, "kane-exact", tmax=60.0)
    run.ts.to_xarray()

They are imported on first use, so that ``import fowtbench`` (and the command line)
stays cheap.
"""
__version__ = "0.1.0"

#: public name -> module that defines it
_EXPORTS = {
    # (not "sweep": fowtbench.sweep is the name of the sweep package, issue 22)
    **{n: "fowtbench.api" for n in ("MODELS", "Model", "Run", "load", "load_raw", "from_raw", "run", "simulate",
                                    "linearize", "import_openfast", "read_results", "difference",
                                    "channel_difference", "plot_comparison")},
    **{n: "fowtbench.case" for n in ("Case", "CaseError", "load_modules")},
    **{n: "fowtbench.results" for n in ("TimeSeries", "ResultsFileError")},
    **{n: "fowtbench.modules" for n in ("LoadModule", "Loads", "PlatformMotion")},
}
__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'fowtbench' has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
