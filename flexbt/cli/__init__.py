"""The ``flexbt`` command line: thin wrappers over the library, one module per command group.

Each group module (``tools``, ``run``, ``test``, ``replay``, ``bench``) registers its own
subcommands with ``register(sub)``. Exit codes: 0 success, 1 a run failed, 2 bad input (unknown
names, malformed files).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from flexbt import __version__
from flexbt.cli import bench, orders, replay, run, test, tools
from flexbt.cli.arguments import Parser
from flexbt.cli.common import EXIT_BAD_INPUT, EXIT_OK, err_console
from flexbt.errors import FlexbtError

GROUPS = (tools, run, test, replay, bench, orders)  # the order of ``flexbt --help``


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="flexbt", description="Behavior-tree task executive for factory robots.")
    parser.add_argument("--version", action="version", version=f"flexbt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for group in GROUPS:
        group.register(sub)
    return parser


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return EXIT_BAD_INPUT


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        return _usage(parser)
    try:
        return func(args)
    except FlexbtError as exc:
        err_console.print(f"[bold red]error:[/] {exc}", highlight=False, markup=True,
                          soft_wrap=True)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        err_console.print("interrupted")
        return 130
    except BrokenPipeError:  # the reader went away (| head): nothing more to say
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
