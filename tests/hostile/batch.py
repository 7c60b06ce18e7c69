"""The child process of the hostile suite: runs the cases of one kind through ``robpath.cli.main`` in this one
process (the imports are paid once) under the memory ceiling its parent set, and prints one JSON line per case:
exit code, output, errors, seconds, and this process's peak resident memory so far [MB].

``python batch.py KIND FOLDER``: the cases' files are written under FOLDER.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cases import all_cases, materialise  # noqa: E402
from ceiling import own_peak_mb  # noqa: E402


def main(kind: str, folder: str) -> None:
    from robpath.cli import main as robpath_main

    for number, case in enumerate(c for c in all_cases() if c.kind == kind):
        where = Path(folder) / str(number)
        where.mkdir()
        argv = materialise(case, where)
        out, err = io.StringIO(), io.StringIO()
        start = time.perf_counter()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = robpath_main(argv)
            except BaseException as crash:          # noqa: BLE001 - a crash is what this suite looks for
                import traceback

                traceback.print_exc(file=err)
                code = f"crash: {type(crash).__name__}"
        seconds = time.perf_counter() - start
        peak = own_peak_mb()
        print(json.dumps({"name": case.name, "returncode": code, "stdout": out.getvalue()[-20000:],
                          "stderr": err.getvalue()[-20000:], "seconds": seconds, "peak_mb": peak}), flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:3])
