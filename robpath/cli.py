"""The command line: argument parsing and the subcommands; the only place that turns errors into exit codes."""

from __future__ import annotations

import argparse
import os
import sys

from robpath import __version__
from robpath.errors import RobpathError

EXIT_OK = 0
EXIT_NOT_ARRIVED = 1
EXIT_BAD_INPUT = 2
EXIT_BROKEN_PIPE = 141        # 128 + SIGPIPE, what a shell reports for a command whose reader went away


class _Parser(argparse.ArgumentParser):
    """argparse that exits with 2 and one line, like every other bad input."""

    def error(self, message):
        self.print_usage(sys.stderr)
        raise SystemExit(f"robpath: error: {message}") from None


NO_DISPLAY_MESSAGE = ("robpath: no display found (neither DISPLAY nor WAYLAND_DISPLAY is set): run it on a desktop, "
                      "or take a picture with 'QT_QPA_PLATFORM=offscreen robpath gui SCENARIO --steps N --screenshot "
                      "FILE.png', or run headless with 'robpath run SCENARIO'")


def _no_display() -> bool:
    """True on Linux (and other X11 systems) when Qt would find no display: it would abort with a misleading line
    about libxcb-cursor0. A chosen platform (QT_QPA_PLATFORM, e.g. offscreen) is Qt's business."""
    if sys.platform in ("win32", "darwin") or os.environ.get("QT_QPA_PLATFORM"):
        return False
    return not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _cmd_gui(args) -> int:
    if _no_display():
        print(NO_DISPLAY_MESSAGE, file=sys.stderr)
        return EXIT_BAD_INPUT
    from robpath.gui.app import run_gui  # Qt is imported only for this command

    return run_gui(args)


def _cmd_validate(args) -> int:
    from robpath.io import load_scenario
    from robpath.io.advice import file_warnings

    known = _technique_names()
    failed = False
    for path in args.scenarios:
        try:
            scenario = load_scenario(path, known_techniques=known)
        except RobpathError as err:
            failed = True
            print(str(err), file=sys.stderr)
        else:
            for warning in file_warnings(path, scenario):      # valid all the same: exit 0
                print(warning, file=sys.stderr)
            print(f"{path}: ok")
    return EXIT_BAD_INPUT if failed else EXIT_OK


def _cmd_run(args) -> int:
    import json
    from pathlib import Path

    from robpath.engine.report import metrics_dict, run_to_end, trajectory_arrays
    from robpath.engine.simulation import Simulation
    from robpath.io import load_scenario

    _check_outputs(args, ("out", "trajectory"))     # before the run, so that its result is not lost at the end
    scenario = load_scenario(args.scenario, known_techniques=_technique_names())
    if args.technique is not None:
        _check_technique(args.technique)
    sim = Simulation(scenario, technique=args.technique, seed=args.seed)
    steps = scenario.sim.max_steps if args.steps is None else args.steps
    if steps < 0:
        raise RobpathError(f"--steps: expected a number of steps >= 0, got {steps}")
    record = [] if args.trajectory else None
    bar = None
    if sys.stderr.isatty() and not args.quiet:
        from tqdm import tqdm
        bar = tqdm(total=steps, unit="step", file=sys.stderr, leave=False)
    try:
        wall = run_to_end(sim, steps, on_step=(lambda _k: bar.update(1)) if bar else None, record=record)
    finally:
        if bar is not None:
            bar.close()
    report = metrics_dict(sim, Path(args.scenario).name, wall)
    if args.trajectory:
        from robpath.io.trajectory import write_trajectory
        with _output_errors("--trajectory", args.trajectory):
            write_trajectory(args.trajectory, trajectory_arrays(sim, record))
    text = json.dumps(report, indent=2) if args.json else _summary_table(report)
    if args.out:
        from robpath.io.atomic import atomic_write_text
        with _output_errors("--out", args.out):
            atomic_write_text(args.out, text + "\n")
    else:
        print(text)
    if args.require_arrival and not report["all_arrived"]:
        return EXIT_NOT_ARRIVED
    return EXIT_OK


def _cmd_sweep(args) -> int:
    from robpath.sweep import run_sweep

    done: list[dict] = []
    rows = run_sweep(args.sweep, args.out, workers=args.workers, scheduler=args.scheduler, batch=args.batch,
                     progress=sys.stderr.isatty() and not args.quiet, report=done)
    counts = done[0]
    print(f"{counts['runs']} runs ({counts['computed']} computed, {counts['reused']} already in {args.out}); "
          f"{sum(1 for r in rows if r['all_arrived'])} with every robot arrived")
    print(f"table: {os.path.join(args.out, 'results.csv')}; summary: {os.path.join(args.out, 'summary.md')}; "
          f"plots: {os.path.join(args.out, 'plots')}")
    return EXIT_OK


def _check_outputs(args, names) -> None:
    """Refuse (RobpathError) an output option whose file cannot be written, naming the option and the file."""
    from robpath.io.atomic import output_problem

    for name in names:
        path = getattr(args, name, None)
        if path:
            problem = output_problem(path)
            if problem:
                raise RobpathError(f"--{name} {path}: cannot write there: {problem}")


class _output_errors:
    """Turn an OSError while writing an output file into one line naming the option and the file."""

    def __init__(self, option: str, path):
        self.option, self.path = option, path

    def __enter__(self):
        return self

    def __exit__(self, kind, err, _trace):
        if kind is not None and issubclass(kind, OSError):
            raise RobpathError(f"{self.option} {self.path}: cannot write there: {err.strerror or err}") from None
        return False


def _non_negative_int(text: str) -> int:
    """argparse type of --seed: an integer >= 0 (NumPy's generators take no negative seed)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {value}")
    return value


def _summary_table(r: dict) -> str:
    from robpath.engine.report import format_clearance

    def fmt(x):
        return format_clearance(x, missing="-")
    rows = [
        ("scenario", r["scenario"]), ("technique", r["technique"]), ("seed", r["seed"]),
        ("robots / targets / obstacles", f"{r['robots']} / {r['targets']} / {r['obstacles']}"),
        ("steps (simulated time)", f"{r['steps']} ({r['sim_time']:.2f} s)"),
        ("wall time (steps per second)", f"{r['wall_time']:.2f} s ({r['steps_per_second'] or 0:.0f})"),
        ("arrived", f"{r['arrived']} of {r['robots']}" + ("  (all)" if r["all_arrived"] else "")),
        ("collisions robot-obstacle / robot-robot",
         f"{r['collisions']['robot_obstacle']} / {r['collisions']['robot_robot']}"),
        ("min clearance obstacle / robot [m]",
         f"{fmt(r['min_clearance']['obstacle'])} / {fmt(r['min_clearance']['robot'])}"),
        ("path length mean / max [m]", f"{r['path_length']['mean']:.2f} / {r['path_length']['max']:.2f}"),
        ("conflicts detected / negotiated / waits",
         f"{r['conflicts']['detected']} / {r['conflicts']['negotiated']} / {r['conflicts']['waits']}"),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


def _check_technique(name: str) -> None:
    from robpath.engine.techniques import make_technique
    try:
        make_technique(name)
    except RobpathError as err:
        raise RobpathError(f"--technique: {err.message if hasattr(err, 'message') else err}") from None


def _cmd_import(args) -> int:
    from robpath.io.map_import import import_map, write_import

    scenario = import_map(args.map, args.out, scen=args.scen, agents=args.agents, cell_size=args.cell_size,
                          robot_radius=args.robot_radius, unknown=args.unknown)
    write_import(scenario, args.out)
    print(f"{args.out}: {len(scenario.robots)} robots, {len(scenario.targets)} targets on a "
          f"{scenario.world.width:g} × {scenario.world.height:g} m map")
    return EXIT_OK


def _cmd_techniques(args) -> int:
    from robpath.engine.techniques import technique_summaries

    summaries = technique_summaries()
    width = max(map(len, summaries))
    for name, summary in summaries.items():
        print(f"{name:<{width}}  {summary}")
    return EXIT_OK


def _cmd_field(args) -> int:
    from robpath.plots.field_plot import cmd_field

    return cmd_field(args)


def _cmd_emulate(args) -> int:
    from robpath.hardware.emulator import cmd_emulate

    return cmd_emulate(args)


def _cmd_real(args) -> int:
    from robpath.hardware.realmode import cmd_real

    return cmd_real(args)


def _cmd_bench(args) -> int:
    import json

    from robpath.engine.bench import bench_engine, bench_orca, require_pyrvo

    try:
        sizes = [int(x) for x in args.robots.split(",") if x.strip()]
    except ValueError:
        raise RobpathError(f"--robots: expected numbers separated by commas, got '{args.robots}'") from None
    if not sizes or min(sizes) < 1:
        raise RobpathError(f"--robots: expected positive numbers, got '{args.robots}'")
    for flag, value in (("--steps", args.steps), ("--frames", args.frames)):
        if value < 1:
            raise RobpathError(f"{flag}: expected a positive number, got {value}")
    if args.crowds is not None:
        return _bench_crowds(args)
    if args.orca:
        require_pyrvo()         # fail before the RobPath runs, not after them
    results = [bench_engine(n, args.steps, technique=args.technique, conflicts=not args.no_conflicts)
               for n in sizes]
    orca = []
    if args.orca:
        for r in results:
            o = bench_orca(r["robots"], args.steps)
            # RobPath's engine step over ORCA's: above 1 means RobPath is slower
            o["ratio_vs_do_step"] = round(r["ms_per_step_median"] / max(o["ms_per_step_median"], 1e-9), 3)
            o["ratio_vs_do_step_and_python"] = round(
                r["ms_per_step_median"] / max(o["ms_per_step_median"] + o["python_ms_per_step_median"], 1e-9), 3)
            orca.append(o)
    loads = _bench_load(sizes) if args.load else []
    live = _bench_live_window(sizes, args) if args.gui else []
    if args.json:
        out = {"engine": results, "orca": orca, "load": loads, "live_window": live}
        print(json.dumps({k: v for k, v in out.items() if k == "engine" or v}, indent=2))
    else:
        _print_bench_tables(results, orca, loads, live)
    return EXIT_OK


def _print_bench_tables(results: list[dict], orca: list[dict], loads: list[dict], live: list[dict]) -> None:
    """``robpath bench``'s tables: the engine, and ORCA, loading and the live window where they were measured."""
    print(f"{'robots':>8}  {'ms/step':>9}  {'x real time':>11}  {'build s':>8}  {'bytes/robot':>11}")
    for r in results:
        print(f"{r['robots']:>8}  {r['ms_per_step_median']:>9.3f}  {r['real_time_factor']:>11.1f}  "
              f"{r['build_s']:>8.3f}  {r['state_bytes_per_robot']:>11.0f}")
    if orca:
        p = orca[0]["params"]
        print(f"\nORCA (pyrvo {orca[0]['pyrvo']}): neighbour distance {p['neighbor_dist']} m, "
              f"max neighbours {p['max_neighbors']}, time horizon {p['time_horizon']} s, "
              f"obstacle horizon {p['time_horizon_obst']} s; ratio = RobPath ms / ORCA ms")
        print(f"{'robots':>8}  {'robpath ms':>10}  {'doStep ms':>9}  {'python ms':>9}  "
              f"{'ratio/doStep':>12}  {'ratio/doStep+py':>15}")
        for r, o in zip(results, orca):
            print(f"{r['robots']:>8}  {r['ms_per_step_median']:>10.3f}  {o['ms_per_step_median']:>9.3f}  "
                  f"{o['python_ms_per_step_median']:>9.3f}  {o['ratio_vs_do_step']:>12.2f}  "
                  f"{o['ratio_vs_do_step_and_python']:>15.2f}")
    if loads:
        print("\nLoading the same worlds from a file (explicit robots and targets, written by the saver)")
        print(f"{'robots':>8}  {'file MB':>8}  {'load s':>7}  {'build s':>7}")
        for w in loads:
            print(f"{w['robots']:>8}  {w['file_mb']:>8.1f}  {w['load_s']:>7.2f}  {w['build_s']:>7.2f}")
    if live:
        print(f"\nLive window (offscreen {LIVE_WINDOW_SIZE}, trails on, one step and one repaint a frame)")
        print(f"{'robots':>8}  {'fps':>7}  {'engine ms':>9}  {'paint ms':>8}  {'paint-only fps':>14}")
        for w in live:
            print(f"{w['robots']:>8}  {w['fps']:>7.1f}  {w['engine_ms']:>9.2f}  {w['paint_ms']:>8.2f}  "
                  f"{w['paint_only_fps']:>14.1f}")


LIVE_WINDOW_SIZE = "1280×800"


def _bench_crowds(args) -> int:
    """``robpath bench --crowds [NAMES]``: the crowd worlds, RobPath (with ``--technique`` and ``--no-conflicts``)
    and, with pyrvo installed, ORCA."""
    import json
    import sys

    from robpath.engine.crowdbench import crowd_table, crowd_worlds, run_crowds

    names = None if args.crowds == "all" else [x.strip() for x in args.crowds.split(",") if x.strip()]
    known = [w.name for w in crowd_worlds(full=True)]
    unknown = [x for x in names or [] if x not in known]
    if unknown:
        raise RobpathError(f"--crowds: unknown world '{unknown[0]}'; known: {', '.join(known)}")
    _check_technique(args.technique)
    try:
        import pyrvo  # noqa: F401
        orca = True
    except ImportError:
        orca = False
        print("ORCA left out: it needs the pyrvo package (pip install robpath[orca])", file=sys.stderr)
    rows = run_crowds(names, orca=orca, technique=args.technique, conflicts=not args.no_conflicts)
    print(json.dumps(rows, indent=2) if args.json else crowd_table(rows))
    return EXIT_OK


def _bench_load(sizes: list[int]) -> list[dict]:
    """Seconds to load each benchmark world from a scenario file, and then to build its Simulation."""
    import tempfile
    import time

    from robpath.engine.benchworld import bench_scenario
    from robpath.engine.simulation import Simulation
    from robpath.io.bench import time_load

    out = []
    for n in sizes:
        with tempfile.TemporaryDirectory() as folder:
            timing, scenario = time_load(bench_scenario(n), folder)
        start = time.perf_counter()
        Simulation(scenario)
        out.append({"robots": n, **timing, "build_s": round(time.perf_counter() - start, 3)})
    return out


def _bench_live_window(sizes: list[int], args) -> list[dict]:
    """The live window's frame rate at every size, on Qt's offscreen platform unless another one was chosen."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from robpath.gui.bench import bench_live_window
    keys = ("robots", "fps", "engine_ms", "paint_ms", "paint_only_fps")
    return [{k: round(v, 3) if isinstance(v, float) else v for k, v in
             bench_live_window(n, args.frames, technique=args.technique).items() if k in keys} for n in sizes]


def _technique_names():
    from robpath.engine.techniques import technique_names

    return technique_names()


def _add_gui_command(sub) -> None:
    p = sub.add_parser("gui", help="open the editor and live simulator")
    p.add_argument("scenario", nargs="?", default=None, metavar="SCENARIO",
                   help="scenario file (default: the bundled default scenario)")
    p.add_argument("--run", action="store_true", help="start the simulation at once")
    p.add_argument("--steps", type=int, default=None, metavar="N",
                   help="with --screenshot or --record: run N ticks, save, exit")
    p.add_argument("--screenshot", default=None, metavar="FILE.png", help="with --steps: save the window as a PNG")
    p.add_argument("--record", default=None, metavar="FILE", help="with --steps: record the run (.gif or .mp4)")
    p.set_defaults(func=_cmd_gui)


def _add_validate_command(sub) -> None:
    p = sub.add_parser("validate", help="check scenario files; prints ok or the errors")
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO")
    p.set_defaults(func=_cmd_validate)


def _add_run_command(sub) -> None:
    p = sub.add_parser("run", help="run a scenario headless and report the metrics")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--steps", type=int, default=None, help="step budget (default: the scenario's sim.max_steps)")
    p.add_argument("--technique", default=None, help="override the scenario's technique")
    p.add_argument("--seed", type=_non_negative_int, default=None, help="override the scenario's seed (>= 0)")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--out", default=None, metavar="FILE", help="write the report to FILE instead of stdout")
    p.add_argument("--trajectory", default=None, metavar="FILE", help="write every pose to FILE (.csv or .npz)")
    p.add_argument("--require-arrival", action="store_true", help="exit 1 unless every robot arrived")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_run)


def _add_sweep_command(sub) -> None:
    p = sub.add_parser("sweep", help="run a sweep file's runs (scenarios x techniques x values x seeds) and "
                                     "write their table, summary and plots")
    p.add_argument("sweep", metavar="SWEEP", help="the sweep file (YAML)")
    p.add_argument("--out", required=True, metavar="DIR", help="the sweep's folder; runs already there are reused")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="local worker processes (default: one per core; 0: in this process)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on an existing Dask cluster (tcp://host:8786) instead of local workers")
    p.add_argument("--batch", type=int, default=None, metavar="N",
                   help="worlds of one configuration stepped together at most (default 32; 1: one at a time)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sweep)


def _add_field_command(sub) -> None:
    p = sub.add_parser("field", help="plot the total potential one robot sees (classic and modified side by side)")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--out", required=True, metavar="FILE", help="the figure file (.png, .svg or .pdf)")
    p.add_argument("--kind", choices=("contour", "surface", "line"), default=None)
    p.add_argument("--robot", default=None, metavar="ID", help="whose view (default: the first robot)")
    p.set_defaults(func=_cmd_field)


def _add_bench_command(sub) -> None:
    p = sub.add_parser("bench", help="engine throughput on generated worlds")
    p.add_argument("--robots", default="1000,10000,100000", help="comma-separated robot counts")
    p.add_argument("--steps", type=int, default=20, help="timed steps per size")
    p.add_argument("--technique", default="modified-escape")
    p.add_argument("--no-conflicts", action="store_true", help="turn the Petri net off")
    p.add_argument("--json", action="store_true")
    p.add_argument("--orca", action="store_true",
                   help="also run ORCA (RVO2, the optional pyrvo package) on the same worlds and print the ratios")
    p.add_argument("--load", action="store_true",
                   help="also time loading each world from a scenario file with every robot and target written out")
    p.add_argument("--gui", action="store_true",
                   help="also measure the live window's frames per second (engine and painting), offscreen")
    p.add_argument("--frames", type=int, default=30, help="timed frames per size with --gui")
    p.add_argument("--crowds", nargs="?", const="all", default=None, metavar="WORLDS",
                   help="instead: the crowd worlds (circle swaps, blocks, doorway, random swaps), RobPath (with "
                        "--technique and --no-conflicts) beside ORCA, measured from recorded positions; optionally "
                        "a comma-separated list of world names")
    p.set_defaults(func=_cmd_bench)


def _add_emulate_command(sub) -> None:
    p = sub.add_parser("emulate", help="emulated robots that speak the UDP protocol (try real mode without hardware)")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--noise", type=float, default=0.0, metavar="S",
                   help="σ of the reported x, y [m] (heading: S rad per metre); default 0")
    p.add_argument("--latency", type=float, default=0.0, metavar="MS", help="one-way delay [ms]; default 0")
    p.add_argument("--loss", type=float, default=0.0, metavar="P",
                   help="probability a datagram is lost, each direction; default 0")
    p.add_argument("--port", type=int, default=None, metavar="P",
                   help="RobPath's UDP port (default: the scenario's hardware.bind)")
    p.add_argument("--seed", type=_non_negative_int, default=0, metavar="S", help="seed of noise and loss; default 0")
    p.add_argument("--host", default=None, help="RobPath's host (default: the scenario's hardware.bind)")
    p.add_argument("--duration", type=float, default=None, metavar="SECONDS", help="stop after this long")
    p.add_argument("--status", default=None, metavar="FILE", help="keep FILE updated with the robots' truth")
    p.set_defaults(func=_cmd_emulate)


def _add_real_command(sub) -> None:
    p = sub.add_parser("real", help="drive real robots (or the emulator) over the scenario's hardware link")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--steps", type=int, default=None, help="tick budget (default: the scenario's sim.max_steps)")
    p.add_argument("--port", type=int, default=None, metavar="P", help="override the hardware.bind port")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--require-arrival", action="store_true", help="exit 1 unless every robot arrived")
    p.set_defaults(func=_cmd_real)


def _add_import_command(sub) -> None:
    p = sub.add_parser("import", help="write a scenario around a map (ROS map_server .yaml or MovingAI .map)")
    p.add_argument("map", metavar="MAP", help="a ROS map's .yaml (beside its PGM or PNG) or a MovingAI .map")
    p.add_argument("--scen", default=None, metavar="FILE", help="a MovingAI .scen file: its agents become robots")
    p.add_argument("--agents", type=int, default=None, metavar="K", help="with --scen: the first K agents only")
    p.add_argument("--cell-size", type=float, default=None, metavar="M",
                   help="metres per cell (default: a ROS map's resolution; 1 for a MovingAI map)")
    p.add_argument("--robot-radius", type=float, default=None, metavar="R", help="robot radius [m]; default 0.3")
    p.add_argument("--unknown", choices=("occupied", "free"), default="occupied",
                   help="what a ROS map's unknown cells count as (default: occupied)")
    p.add_argument("--out", required=True, metavar="SCENARIO.yaml", help="the scenario file to write")
    p.set_defaults(func=_cmd_import)


def _add_techniques_command(sub) -> None:
    p = sub.add_parser("techniques", help="list the navigation techniques")
    p.set_defaults(func=_cmd_techniques)


# the commands in the order ``robpath --help`` lists them
_COMMANDS = (_add_gui_command, _add_validate_command, _add_run_command, _add_sweep_command, _add_field_command,
             _add_bench_command, _add_emulate_command, _add_real_command, _add_import_command,
             _add_techniques_command)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="robpath", description="Navigate many mobile robots with potential fields. "
                                                 "Plain 'robpath', without a command, opens the editor "
                                                 "(like 'robpath gui').")
    parser.add_argument("--version", action="version", version=f"robpath {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    for add_command in _COMMANDS:
        add_command(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:
        if isinstance(stop.code, str):
            print(stop.code, file=sys.stderr)
            return EXIT_BAD_INPUT
        return int(stop.code or 0)
    if args.command is None:
        args = parser.parse_args(["gui"])
    try:
        code = args.func(args)
        sys.stdout.flush()            # a closed pipe shows here, not at exit where it could not be caught
        return code
    except BrokenPipeError:
        # the reader went away (robpath run ... | head -1): the output is not wanted; Python's recipe points
        # stdout at devnull so that the flush at exit does not complain a second time
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except RobpathError as err:
        print(f"robpath: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("robpath: interrupted", file=sys.stderr)
        return 130
