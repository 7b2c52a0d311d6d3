"""Where the examples write: the folder given as the first argument, else $NU_EXAMPLES_OUT, else a new
temporary folder (never the current one)."""
import os
from pathlib import Path
import sys
import tempfile


def out_dir() -> Path:
    where = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("NU_EXAMPLES_OUT")
    path = Path(where) if where else Path(tempfile.mkdtemp(prefix="nu_exudyn_examples_"))
    path.mkdir(parents=True, exist_ok=True)
    return path
