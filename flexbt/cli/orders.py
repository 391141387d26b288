"""``flexbt orders``: work orders run as a shift in the simulated cell."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.table import Table

from flexbt.cli.arguments import non_negative_int, positive_float, positive_int, seed
from flexbt.cli.common import EXIT_FAILED, EXIT_OK, add_live_arg, console, err_console, print_json
from flexbt.errors import FlexbtError
from flexbt.orders.report import order_line
from flexbt.paths import state_path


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
    recorder = None
    if args.record:
        from flexbt.record.fleet_recorder import FleetRecorder

        recorder = FleetRecorder(args.record)
        recorder.shift = {"arrivals": [[at, order.body] for at, order in arrivals],
                          "robots": args.robots, "time_limit": args.time_limit}
    out = cell.run(recorder)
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
    p.add_argument("--record", metavar="FILE.mcap", help="record the shift: every robot, and "
                   "the orchestrator's decisions on /orders/decisions")
    p.add_argument("--time-limit", type=positive_int, default=3600,
                   help="simulated seconds the shift may last (default: 3600)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_orders_run)
    for name, func, what in (("submit", cmd_orders_submit, "send orders (a file) to a server"),
                             ("status", cmd_orders_status, "orders' state on a server")):
        p = orders_sub.add_parser(name, help=what)
        if name == "submit":
            p.add_argument("file", help="one order (JSON or YAML) or {orders: [...]}")
        else:
            p.add_argument("id", nargs="?", help="one order (default: all)")
        p.add_argument("--url", required=True, help="the server, as http://127.0.0.1:8080")
        p.add_argument("--token-file", required=True, metavar="FILE", help="the API token")
        p.add_argument("--json", action="store_true", help="print JSON")
        p.set_defaults(func=func)
    register_serve(sub)


def _client(args: argparse.Namespace, method: str, path: str, body: object = None) -> object:
    """One request to a ``flexbt serve`` API; its JSON, or a one-line error."""
    import urllib.error

    from flexbt.orders.client import api_request
    from flexbt.orders.server import read_token

    try:
        status, out = api_request(args.url, read_token(args.token_file), method, path, body)
    except urllib.error.URLError as exc:
        raise FlexbtError(f"{args.url}: cannot reach the server ({exc.reason}); is flexbt "
                          "serve running there?") from None
    if status >= 400:
        detail = (out or {}).get("detail", "") if isinstance(out, dict) else ""
        if isinstance(detail, list):
            detail = "; ".join(f"{d['field']}: {d['message']}" for d in detail)
        raise FlexbtError(f"{args.url}{path}: HTTP {status}: {detail}")
    return out


def cmd_orders_submit(args: argparse.Namespace) -> int:
    from flexbt import yamlio
    data = yamlio.plain(yamlio.load(args.file))
    bodies = data.get("orders", []) if isinstance(data, dict) and "orders" in data else [data]
    results = [_client(args, "POST", "/api/v1/orders", body) for body in bodies]
    if args.json:
        print_json(results)
    else:
        for r in results:
            console.print(f"{r['id']}: {r['state']}", highlight=False)
    return EXIT_OK


def cmd_orders_status(args: argparse.Namespace) -> int:
    out = _client(args, "GET", f"/api/v1/orders/{args.id}" if args.id else "/api/v1/orders")
    if args.json:
        print_json(out)
        return EXIT_OK
    for o in [out] if args.id else out:
        console.print(order_line(o), highlight=False)
    return EXIT_OK


def cmd_serve(args: argparse.Namespace) -> int:
    import socket

    import uvicorn

    from flexbt.orders.server import make_app, read_token
    from flexbt.orders.service import OrderService

    if not args.token_file:
        raise FlexbtError("flexbt serve needs --token-file FILE: a secret of 16 or more "
                          "characters that every request sends as 'Authorization: Bearer "
                          "TOKEN' (there is no default token)")
    token = read_token(args.token_file)
    db = Path(args.db) if args.db else state_path("orders.db")
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((args.host, args.port))
    except OSError as exc:
        raise FlexbtError(f"--host {args.host} --port {args.port}: cannot listen there "
                          f"({exc.strerror})") from None
    sock.listen(128)  # requests wait in the backlog until the server takes them
    service = OrderService(str(db), args.robots, args.scene, args.seed, args.speed, args.live)
    service.start()
    if service.live_error:
        service.stop()
        raise FlexbtError(service.live_error)
    if service.live is not None:
        url = service.live.url
        err_console.print(f"live view: {url} (in Foxglove: Open connection, Foxglove "
                          f"WebSocket, {url})", highlight=False, markup=False, soft_wrap=True)
    mes = None
    if args.mes:
        from flexbt.orders.mes import MesLink

        mes = MesLink(service, args.mes, args.mes_interval,
                      read_token(args.mes_token_file) if args.mes_token_file else None)
        mes.start()
        service.mes = mes
    host, port = sock.getsockname()[:2]
    err_console.print(f"serving the cell on http://{host}:{port} (API /api/v1, docs /docs); "
                      f"orders kept in {db}", highlight=False, soft_wrap=True)
    server = uvicorn.Server(uvicorn.Config(make_app(service, token), log_level="warning",
                                           lifespan="off"))
    try:
        server.run(sockets=[sock])
    finally:
        if mes is not None:
            mes.stop()
        service.stop()
    return EXIT_OK


def register_serve(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("serve", help="run the cell and serve its work-order HTTP API")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default: "
                   "127.0.0.1, this machine only)")
    p.add_argument("--port", type=non_negative_int, default=8080,
                   help="port (default: 8080; 0: any free one)")
    p.add_argument("--db", metavar="FILE", help="the orders' SQLite file (default: "
                   "$XDG_STATE_HOME/flexbt/orders.db)")
    p.add_argument("--token-file", metavar="FILE", help="the API token (required)")
    p.add_argument("--robots", type=positive_int, default=3, help="robots (default: 3)")
    p.add_argument("--scene", default="fleet_cell", help="the cell (default: fleet_cell)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--speed", type=positive_float, default=1.0,
                   help="simulated seconds per second (default: 1, real time)")
    p.add_argument("--mes", metavar="URL", help="poll this MES for active orders (GET "
                   "URL/api/v1/orders/active) and post each job's state back")
    p.add_argument("--mes-interval", type=positive_float, default=2.0,
                   help="seconds between polls of the MES (default: 2)")
    p.add_argument("--mes-token-file", metavar="FILE", help="the MES's token, if it asks one")
    add_live_arg(p)
    p.set_defaults(func=cmd_serve)
