"""Hostile inputs, generated, each with the outcome it must have; run as a script it prints the summary table.

Every case is one ``robpath`` command on a generated file, run in a child process under a memory ceiling
(``ceiling.py``). A refusal must be one ``file:line: path: message`` line (or argparse's usage and error), with
exit code 2 and no traceback; an accepted case must exit 0. Each case also has a time limit.
"""

from __future__ import annotations

import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

HEAD = "version: 1\nname: hostile\n"
ONE_ROBOT = ("robots:\n  - {id: r1, position: [10.0, 10.0], heading: 0, target: t1}\n"
             "targets:\n  - {id: t1, position: [30.0, 10.0], radius: 0.5}\n")


@dataclass
class Case:
    """kind: the family it belongs to; name: what it is; files: {name: text or bytes} written to a fresh folder;
    argv: the robpath arguments ({dir} is that folder); expect: "refused" or "ok"; match: a regex the error
    (refused) or the output (ok) must contain; ceiling_mb, seconds: what the command may take at most."""

    kind: str
    name: str
    files: dict
    argv: list
    expect: str
    match: str = ""
    ceiling_mb: float = 1500
    seconds: float = 30.0
    marks: list = field(default_factory=list)


def world(width, height=None, extra="", steps=50, body=ONE_ROBOT) -> str:
    height = width if height is None else height
    return (f"{HEAD}world: {{width: {width}, height: {height}, walls: true}}\n"
            f"sim: {{dt: 0.05, max_steps: {steps}, seed: 0}}\n{extra}{body}")


def yaml_cases() -> list[Case]:
    """Files an attacker (or an accident) can hand to the loader."""
    laughs = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
        f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 9)}]\n" for k in range(1, 10))
    cases = [
        ("billion laughs", {"s.yaml": HEAD + laughs + "world: {width: 10, height: 10}\n"}, r"alias"),
        ("python tag", {"s.yaml": HEAD + "world: !!python/object/apply:os.system ['echo owned']\n"}, r"tag"),
        ("nesting a million deep", {"s.yaml": HEAD + "world: " + "[" * 1_000_000 + "\n"}, r"s\.yaml"),
        ("binary", {"s.yaml": bytes(range(256)) * 64}, r"s\.yaml"),
        ("UTF-16", {"s.yaml": (HEAD + "world: {width: 10, height: 10}\n").encode("utf-16")}, r"UTF-8|utf-8"),
        ("NaN world", {"s.yaml": world(".nan")}, r"world\.width"),
        ("infinite world", {"s.yaml": world(".inf")}, r"world\.width"),
        ("1e308 world", {"s.yaml": world("1e308")}, r"world"),
        ("a billion robots", {"s.yaml": world(100, body="robots:\n  - {group: random, count: 1000000000, "
                                                       "area: [0, 0, 100, 100]}\n")}, r"count"),
        ("a huge number", {"s.yaml": world(10, extra="obstacles:\n  - {id: o, type: circle, center: "
                                                     "[1e400, 5], radius: 1}\n")}, r"center"),
        ("not a mapping", {"s.yaml": "- just\n- a list\n"}, r"mapping"),
        ("empty file", {"s.yaml": ""}, r"s\.yaml"),
    ]
    out = [Case("hostile YAML", name, files, ["validate", "{dir}/s.yaml"], "refused", match)
           for name, files, match in cases]
    out.append(Case("hostile YAML", "missing file", {}, ["validate", "{dir}/nowhere.yaml"], "refused",
                    r"nowhere\.yaml"))
    out.append(Case("hostile YAML", "a folder as the file", {"d/keep": ""}, ["validate", "{dir}/d"], "refused",
                    r"d\b"))
    return out


def world_cases() -> list[Case]:
    """Worlds whose size must not cost memory: kilometres wide, with far and moving obstacles."""
    far = lambda w: ("obstacles:\n"                                              # noqa: E731
                     f"  - {{id: far, type: circle, center: [{w - 10}, {w - 10}], radius: 1.0}}\n"
                     "  - {id: mover, type: circle, center: [20.0, 20.0], radius: 1.0, "
                     "motion: {velocity: [0.5, 0.0]}}\n"
                     f"  - {{id: long, type: wall, points: [[5, 5], [{w - 5}, 5]], thickness: 0.2}}\n")
    out = []
    for km in (10, 1000):
        w = km * 1000
        out.append(Case("oversized worlds", f"{km:,} km, one robot", {"s.yaml": world(w)},
                        ["run", "{dir}/s.yaml", "--json"], "ok", r'"steps": 50', ceiling_mb=1000, seconds=30))
        out.append(Case("oversized worlds", f"{km:,} km, far, moving and long obstacles", {"s.yaml": world(w, extra=far(w))},
                        ["run", "{dir}/s.yaml", "--json"], "ok", r'"steps": 50', ceiling_mb=1000, seconds=30))
    out.append(Case("oversized worlds", "1e9 m world, the largest the format allows", {"s.yaml": world("1.0e+9")},
                    ["run", "{dir}/s.yaml", "--json"], "ok", r'"steps": 50', ceiling_mb=1000, seconds=30))
    out.append(Case("oversized worlds", "1e12 m world", {"s.yaml": world("1.0e+12")}, ["run", "{dir}/s.yaml"],
                    "refused", r"world\.width: expected a number between", seconds=30))
    return out


def group_cases() -> list[Case]:
    """Groups whose placement must cost in proportion to the robots, or be refused at once."""
    body = lambda groups: "robots:\n" + groups + "targets:\n  - {id: t1, position: [5, 5], radius: 0.5}\n"  # noqa: E731
    mass = "robot_defaults: {radius: 0.0}\n"
    grids = "".join("  - {group: grid, count: 5000, area: [0, 0, 100, 100]}\n" for _ in range(200))
    return [
        Case("oversized groups", "a million random robots in 100 m x 100 m",
             {"s.yaml": world(100, body=body("  - {group: random, count: 1000000, area: [0, 0, 100, 100]}\n"))},
             ["validate", "{dir}/s.yaml"], "refused", r"room for 1000000 robots.*at most \d+ can fit",
             ceiling_mb=1000, seconds=20),
        Case("oversized groups", "a million grid robots in 100 m x 100 m",
             {"s.yaml": world(100, body=body("  - {group: grid, count: 1000000, area: [0, 0, 100, 100]}\n"))},
             ["validate", "{dir}/s.yaml"], "refused", r"room for 1000000 robots", ceiling_mb=1000, seconds=20),
        Case("oversized groups", "100,000 mass points in 10 m x 10 m, run",
             {"s.yaml": world(10, extra=mass, body=body("  - {group: random, count: 100000, area: [0, 0, 10, 10]}\n"))},
             ["run", "{dir}/s.yaml"], "refused", r"start too close together", ceiling_mb=1500, seconds=40),
        Case("oversized groups", "200 overlapping grid groups of 5,000",
             {"s.yaml": world(100, body=body(grids))}, ["validate", "{dir}/s.yaml"], "refused",
             r"robots\[\d+\].*room for 5000 robots", ceiling_mb=1000, seconds=40),
        Case("oversized groups", "100,000 random robots with room",
             {"s.yaml": world(2000, steps=2, body=body("  - {group: random, count: 100000, area: [0, 0, 2000, 2000]}\n"))},
             ["validate", "{dir}/s.yaml"], "ok", r": ok", ceiling_mb=1500, seconds=40),
    ]


def cli_cases() -> list[Case]:
    """Where the output goes, checked before the run; arguments out of range."""
    scenario = {"s.yaml": world(40, steps=20000)}        # a long run: a late error would waste all of it
    readonly = {"s.yaml": world(40, steps=20000), "ro.json": ""}
    return [
        Case("command line", "--out in a missing folder", scenario,
             ["run", "{dir}/s.yaml", "--out", "{dir}/missing-folder/r.json"], "refused",
             r"--out .*missing-folder.*does not exist", seconds=10),
        Case("command line", "--trajectory in a missing folder", scenario,
             ["run", "{dir}/s.yaml", "--trajectory", "{dir}/missing/t.csv"], "refused", r"--trajectory .*does not exist",
             seconds=10),
        Case("command line", "--out onto a read-only file", readonly,
             ["run", "{dir}/s.yaml", "--out", "{dir}/ro.json"], "refused", r"--out .*read-only", seconds=10),
        Case("command line", "--out onto a folder", scenario,
             ["run", "{dir}/s.yaml", "--out", "{dir}"], "refused", r"--out .*is a folder", seconds=10),
        Case("command line", "--seed -1", scenario, ["run", "{dir}/s.yaml", "--seed", "-1"], "refused",
             r"--seed: expected an integer >= 0, got -1", seconds=10),
        Case("command line", "--steps -5", scenario, ["run", "{dir}/s.yaml", "--steps", "-5"], "refused",
             r"--steps", seconds=10),
    ]


def all_cases() -> list[Case]:
    return yaml_cases() + world_cases() + group_cases() + cli_cases()


def materialise(case: Case, folder: Path) -> list[str]:
    """Write the case's files into ``folder`` (read-only where the name says so); returns its robpath argv."""
    for name, content in case.files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
        if name.startswith("ro."):
            path.chmod(0o444)
    return [a.replace("{dir}", str(folder)) for a in case.argv]


def check(case: Case, outcome) -> list[str]:
    """What is wrong with ``outcome`` for ``case`` (empty when it is handled as expected)."""
    problems = []
    if "Traceback" in outcome.stderr or "MemoryError" in outcome.stderr:
        problems.append("a traceback")
    if outcome.seconds > case.seconds:
        problems.append(f"took {outcome.seconds:.1f} s > {case.seconds:g} s")
    if case.expect == "refused":
        lines = [line for line in outcome.stderr.strip().splitlines() if line.strip()]
        error = lines[-1] if lines else ""
        if outcome.returncode != 2:
            problems.append(f"exit code {outcome.returncode}, expected 2")
        if not re.search(case.match, error):
            problems.append(f"error {error!r} does not match {case.match!r}")
        usage = [line for line in lines[:-1] if not line.startswith(("usage:", " "))]
        if usage:
            problems.append(f"{len(lines)} lines on stderr")
    else:
        if outcome.returncode != 0:
            problems.append(f"exit code {outcome.returncode}: {outcome.stderr.strip()[-300:]}")
        if not re.search(case.match, outcome.stdout):
            problems.append(f"output does not match {case.match!r}")
    return problems


def main() -> int:
    """Run every case and print the table: cases per kind, handled as expected, the worst peak and time."""
    import tempfile

    from ceiling import robpath

    rows: dict[str, list] = {}
    failed = 0
    for case in all_cases():
        with tempfile.TemporaryDirectory() as folder:
            outcome = robpath(*materialise(case, Path(folder)), ceiling_mb=case.ceiling_mb,
                              timeout=case.seconds * 3)
        problems = check(case, outcome)
        failed += bool(problems)
        rows.setdefault(case.kind, []).append((case.name, not problems, outcome.peak_mb, outcome.seconds))
        print(f"{'ok ' if not problems else 'BAD'} {case.kind:18} {case.name:48} {outcome.peak_mb:7.0f} MB "
              f"{outcome.seconds:6.2f} s  {'; '.join(problems)}", file=sys.stderr)
    print("| kind | cases | handled as expected | worst peak memory | worst time |")
    print("|---|---|---|---|---|")
    for kind, results in rows.items():
        peak = max(results, key=lambda r: r[2])
        slow = max(results, key=lambda r: r[3])
        print(f"| {kind} | {len(results)} | {sum(r[1] for r in results)} | {peak[2]:.0f} MB ({peak[0]}) | "
              f"{slow[3]:.1f} s ({slow[0]}) |")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    raise SystemExit(main())
