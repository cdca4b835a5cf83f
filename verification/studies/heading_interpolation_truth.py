"""Verification study ``heading_interpolation_truth`` on its own: writes its figures, metrics.json and report.html.

    python verification/studies/heading_interpolation_truth.py [--quick] [--out results/verification/heading_interpolation_truth]

The same as ``fowtbench verify --only heading_interpolation_truth``; what the study checks and against what is in
the docstring of its module (see fowtbench/studies/registry.py)."""
import sys

from fowtbench.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    if "--out" not in args:
        args += ["--out", "results/verification/heading_interpolation_truth"]
    sys.exit(main(["verify", "--only", "heading_interpolation_truth", *args]))
