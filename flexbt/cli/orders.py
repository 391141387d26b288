"""``flexbt orders``: work orders run as a shift in the simulated cell."""

from __future__ import annotations

import argparse

from rich.table import Table

from flexbt.cli.arguments import positive_int, seed
from flexbt.cli.common import EXIT_FAILED, EXIT_OK, console, print_json


def cmd_orders_run(args: argparse.Namespace) -> int:
    from flexbt.orders.cell import OrderCell
    from flexbt.orders.order import OrderChecker
    from flexbt.orders.queue import OrderQueue
    from flexbt.orders.report import shift_report
    from flexbt.orders.shift import read_shift
    from flexbt.orders.task import load_tasks
    from flexbt.scene.spec import load_scene_spec

    checker = OrderChecker(load_scene_spec(args.scene), load_tasks())
    arrivals = read_shift(args.file, checker)  # every order checked before anything moves
    queue = OrderQueue(args.db or ":memory:")
    cell = OrderCell(queue, args.robots, args.scene, args.seed, time_limit=args.time_limit)
    for at, order in arrivals:
        cell.submit_at(at, order)
    out = cell.run()
    report = shift_report(queue, out["log"], list(cell.ex.robots))
    report["sim_time_s"] = round(out["result"].sim_time_s, 2)
    report["wall_time_s"] = round(out["result"].wall_time_s, 2)
    report["allocation_ms_max"] = round(max(out["log"].allocation_ms, default=0.0), 3)
    report["assignments"] = out["log"].assignments
    queue.close()
    if args.json:
        print_json(report)
    else:
        _print(report)
    return EXIT_OK if report["completed"] == report["orders"] else EXIT_FAILED


def _print(report: dict) -> None:
    table = Table(title="Orders", title_justify="left")
    for col in ("order", "priority", "state", "robots", "started s", "ended s", "reason"):
        table.add_column(col)
    for o in report["per_order"]:
        colour = {"completed": "green", "failed": "red"}.get(o["state"], "yellow")
        table.add_row(o["id"], str(o["priority"]), f"[{colour}]{o['state']}[/]",
                      ", ".join(o["robots"]), str(o["started_s"] or "-"),
                      str(o["ended_s"] or "-"), o["reason"][:60])
    console.print(table)
    util = ", ".join(f"{r} {u * 100:.0f}%" for r, u in report["robot_utilization"].items())
    console.print(f"{report['completed']}/{report['orders']} orders completed, "
                  f"{report['failed']} failed; makespan {report['makespan_s']:.1f} s simulated "
                  f"({report['wall_time_s']:.1f} s wall); tool changes {report['tool_changes']}, "
                  f"dependency violations {report['dependency_violations']}, priority "
                  f"inversions {report['priority_inversions']}; utilization {util}",
                  highlight=False)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``flexbt orders`` and its subcommands."""
    orders = sub.add_parser("orders", help="work orders: a shift in the simulated cell")
    orders_sub = orders.add_subparsers(dest="orders_command", required=True, metavar="COMMAND")
    p = orders_sub.add_parser("run", help="run a shift of orders (a YAML file) as fast as it runs")
    p.add_argument("file", help="the shift: orders: [...] and/or arrivals: [{at_s, order}]")
    p.add_argument("--robots", type=positive_int, default=3, help="robots (default: 3)")
    p.add_argument("--scene", default="fleet_cell", help="the cell (default: fleet_cell)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--db", metavar="FILE", help="keep the queue in this SQLite file (default: "
                   "in memory)")
    p.add_argument("--time-limit", type=positive_int, default=3600,
                   help="simulated seconds the shift may last (default: 3600)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_orders_run)
