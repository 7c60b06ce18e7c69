"""The command line: argument parsing and the subcommands; the only place that turns errors into exit codes."""

from __future__ import annotations

import argparse
import sys

from robpath import __version__
from robpath.errors import RobpathError

EXIT_OK = 0
EXIT_NOT_ARRIVED = 1
EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """argparse that exits with 2 and one line, like every other bad input."""

    def error(self, message):
        self.print_usage(sys.stderr)
        raise SystemExit(f"robpath: error: {message}") from None


def _cmd_validate(args) -> int:
    from robpath.io import load_scenario

    known = _technique_names()
    failed = False
    for path in args.scenarios:
        try:
            load_scenario(path, known_techniques=known)
        except RobpathError as err:
            failed = True
            print(str(err), file=sys.stderr)
        else:
            print(f"{path}: ok")
    return EXIT_BAD_INPUT if failed else EXIT_OK


def _technique_names():
    try:
        from robpath.engine.techniques import technique_names
    except ImportError:      # the engine is optional for validation while it is being built
        return None
    return technique_names()


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="robpath", description="Navigate many mobile robots with potential fields.")
    parser.add_argument("--version", action="version", version=f"robpath {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)

    p = sub.add_parser("validate", help="check scenario files; prints ok or the errors")
    p.add_argument("scenarios", nargs="+", metavar="SCENARIO")
    p.set_defaults(func=_cmd_validate)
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
        args = parser.parse_args(["gui"]) if "gui" in parser._subparsers._group_actions[0].choices else None
        if args is None:
            parser.print_help()
            return EXIT_OK
    try:
        return args.func(args)
    except RobpathError as err:
        print(f"robpath: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("robpath: interrupted", file=sys.stderr)
        return 130
