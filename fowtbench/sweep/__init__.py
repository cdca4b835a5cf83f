"""Sweeps and design-load-case sets on Dask: ``fowtbench sweep SWEEP.toml --out DIR``.

A sweep file (TOML, :mod:`.spec`) names a base case and axes; it expands into runs
(:class:`.spec.RunSpec`), each with a stable id (a hash of the case data, the overrides,
the model, the length and step, :func:`.spec.run_id`). Axes are any ``--set`` key (lists
or ranges), ``model``, ``seed`` (``waves.WaveSeed``), ``failure_line`` and
``failure_time`` (a ``[[mooring.failures]]`` event), ``yaw_offset`` (the whole problem
turned by psi0); they combine as a product, a zip, or zipped groups inside a product.
Named templates (:mod:`.templates`) build the axes of IEC 61400-3-2 DLC 9.1 / 10.1
(every line failing at every time, per seed, per wind speed) and a yaw-offset set.

Execution (:mod:`.execute`) is on ``dask.distributed``: a ``LocalCluster`` with one
single-threaded worker process per core by default, or an existing scheduler
(``--scheduler tcp://host:8786``: ``dask scheduler`` / ``dask worker`` on other machines,
Kubernetes, SLURM/PBS through dask-jobqueue). Each run is one task
(:func:`.worker.execute_run`); a failed or diverged run is recorded with its error type
and message and never stops the sweep.

Where the files go (``files=``): ``"shared"`` (default for a local cluster) - the worker
writes the run's files and its record straight into ``DIR/runs/<id>/``, so DIR must be
reachable under the same path on every worker (a shared file system); ``"client"``
(default with ``--scheduler``) - the worker simulates into its own temporary folder and
returns the files' bytes with the record, the client writes them. Either way the task
carries the case's data (the TOML, includes resolved); files the case refers to (WAMIT
coefficients, tables, meshes) must exist at the same path on the workers, e.g. the
fowtbench checkout on shared storage or installed at the same path.

The output directory (:mod:`.store`): ``plan.json`` (the expanded runs), ``runs/<id>/``
(``record.json``, written last and atomically, plus the time series), ``summary.parquet``
and ``summary.csv`` (one row per run, the axes as columns, statistics per channel,
:mod:`.stats`), ``extremes.csv`` (DLC extremes: the mean over seeds of the seeds'
maxima) and ``plots/``. A run is done when its ``record.json`` exists; running the sweep
again skips done runs (``--retry-failed`` re-runs failed ones) and re-runs interrupted
ones (a folder without a record). :func:`.tables.load_sweep` opens the summary as a
pandas DataFrame or an xarray Dataset indexed by the axes.
"""
from .spec import RunSpec, Sweep, SweepError, expand, read_sweep, run_id  # noqa: F401
