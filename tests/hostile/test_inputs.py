"""The hostile-input suite: every generated case of every kind (hostile YAML, oversized worlds and groups, bad
output paths and arguments) handled as expected, under a memory ceiling so that a regression fails instead of
swapping; plus the checks that need a process of their own (a reader that goes away, a read-only file system)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cases import all_cases, check
from ceiling import REPO, child_env, run_limited

HERE = Path(__file__).resolve().parent
KINDS = sorted({case.kind for case in all_cases()})


class Result:
    """One case's outcome as the batch child reports it."""

    def __init__(self, row: dict):
        self.__dict__.update(row)


@pytest.mark.parametrize("kind", KINDS)
def test_every_case_is_handled_as_expected_under_the_ceiling(kind, tmp_path):
    cases = [case for case in all_cases() if case.kind == kind]
    ceiling = max(case.ceiling_mb for case in cases)
    outcome = run_limited([sys.executable, str(HERE / "batch.py"), kind, str(tmp_path)], ceiling_mb=ceiling,
                          timeout=sum(case.seconds for case in cases) + 30)
    rows = [Result(json.loads(line)) for line in outcome.stdout.splitlines() if line.startswith("{")]
    assert len(rows) == len(cases), f"the batch stopped after {len(rows)} cases:\n{outcome.stderr[-3000:]}"
    failures = [f"{case.name}: {'; '.join(problems)}" for case, row in zip(cases, rows)
                if (problems := check(case, row))]
    assert not failures, "\n".join(failures)
    assert max(row.peak_mb for row in rows) < ceiling      # the batch's own peak, not its parent's at fork


def test_a_reader_that_goes_away_ends_the_run_quietly(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "robpath", "run", str(REPO / "scenarios" / "fig10_thousand_robots.yaml"),
                             "--steps", "1", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=child_env())
    first = proc.stdout.readline()          # `| head -1`: one line of a 160 kB report, then the reader is gone
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 141 and first.strip() == b"{"
    assert "Traceback" not in err and "BrokenPipeError" not in err and err == ""


@pytest.mark.skipif(shutil.which("unshare") is None, reason="needs unshare(1) for a private read-only mount")
def test_an_output_on_a_read_only_file_system_is_refused_before_the_run(tmp_path):
    mount = tmp_path / "ro"
    mount.mkdir()
    script = (f"mount -t tmpfs -o ro tmpfs {mount} || exit 99; "
              f"exec {sys.executable} -m robpath run {REPO / 'scenarios' / 'default.yaml'} --out {mount}/r.json")
    done = subprocess.run(["unshare", "-m", "sh", "-c", script], capture_output=True, text=True, env=child_env(),
                          timeout=120, check=False)
    if done.returncode == 99 or "unshare failed" in done.stderr or "Operation not permitted" in done.stderr:
        pytest.skip("no permission for a private mount here")
    assert done.returncode == 2 and done.stderr.strip().endswith("is on a read-only file system"), done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
