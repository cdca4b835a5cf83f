"""Console plumbing shared by the commands: sending what compiled libraries print to a file."""
from __future__ import annotations

import contextlib
import os
import sys
from pathlib import Path


@contextlib.contextmanager
def stdout_to(path: Path):
    """Send this process's stdout (file descriptor 1, so also what compiled libraries such
    as Exudyn print, and ``sys.stdout``, which Exudyn's ``exu.Print`` writes through) to
    ``path`` for the duration; the console keeps the progress bar (stderr)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    sys.stdout.flush()
    saved = os.dup(1)
    with open(path, "a") as f:
        os.dup2(f.fileno(), 1)
        try:
            with contextlib.redirect_stdout(f):
                yield
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
