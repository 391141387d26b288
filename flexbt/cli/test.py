"""``flexbt test``: missions with ``expect:`` run as tests over seeds, in parallel or on Ray."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.markup import escape
from rich.table import Table

from flexbt.cli.arguments import fraction, non_negative_int
from flexbt.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    add_skills_arg,
    console,
    print_json,
    recordings_dir,
)
from flexbt.errors import FlexbtError


def cmd_test(args: argparse.Namespace) -> int:
    from datetime import UTC, datetime

    from flexbt.seeds import parse_seeds
    from flexbt.testing.campaign import (
        CampaignOptions,
        discover,
        mission_seeds,
        per_mission,
        stats,
        timed_campaign,
    )
    from flexbt.testing.trial import Trial

    paths = args.paths or (["trees"] if Path("trees").is_dir() else [])
    if not paths:
        raise FlexbtError("no missions given and no trees/ folder here; give .tree files or "
                          "folders")
    missions = discover(paths)
    if not missions:
        raise FlexbtError(f"no .tree missions with expect: under {', '.join(paths)}")
    try:
        override = parse_seeds(args.seeds) if args.seeds else None
    except ValueError as exc:
        raise FlexbtError(f"--seeds {exc}") from None
    record_dir = ""
    if not args.no_record:
        base = recordings_dir(args.record_dir)
        record_dir = str(base / f"test-{datetime.now(UTC).strftime('%Y%m%d-%H%M%S')}")
    skills = tuple(args.skills or ())
    trials = [Trial(str(m), seed, record_dir, args.keep_recordings, skills)
              for m in missions for seed in (override or mission_seeds(m))]
    options = CampaignOptions(args.jobs, record_dir, args.keep_recordings, args.ray or "",
                              skills)
    workers = 1 if args.ray else min(options.n_workers, len(trials))
    progress = None if args.json or not console.is_terminal else _progress(len(trials))
    results, wall = timed_campaign(trials, options, progress)
    if progress is not None:
        progress.done()
    summary = stats(results, wall, workers)
    if args.junit:
        from flexbt.testing.junit import write_junit

        write_junit(results, args.junit)
    if args.json:
        summary["per_mission"] = per_mission(results)
        print_json(summary)
    else:
        _print_test_summary(results, summary, args)
    if any(r.failure_class == "bad input" for r in results):
        return EXIT_BAD_INPUT
    if args.min_rate is not None:
        return EXIT_OK if summary["rate"] >= args.min_rate else EXIT_FAILED
    return EXIT_OK if summary["successes"] == summary["trials"] else EXIT_FAILED


def _progress(total: int):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    bar = Progress("[progress.description]{task.description}", BarColumn(),
                   MofNCompleteColumn(), TimeElapsedColumn(), console=console, transient=True,
                   auto_refresh=False)  # no refresh thread: workers can be forked safely
    task = bar.add_task("missions", total=total)
    failed = [0]
    bar.start()

    def update(result) -> None:
        failed[0] += int(not result.ok)
        bar.update(task, advance=1, description=f"missions ({failed[0]} failed)")
        bar.refresh()

    update.done = bar.stop  # type: ignore[attr-defined]
    return update


def _print_test_summary(results, summary: dict, args: argparse.Namespace) -> None:
    from flexbt.testing.campaign import per_mission

    table = Table(title="flexbt test", title_justify="left")
    for col in ("mission", "trials", "passed", "rate", "sim time mean s"):
        table.add_column(col, justify="right" if col != "mission" else "left")
    for name, m in per_mission(results).items():
        colour = "green" if m["successes"] == m["trials"] else "red"
        table.add_row(name, str(m["trials"]), f"[{colour}]{m['successes']}[/]",
                      f"{m['rate'] * 100:.1f}%", f"{m['sim_time_mean_s']:.1f}")
    console.print(table)
    lo, hi = summary["rate_ci95"]
    console.print(f"{summary['successes']}/{summary['trials']} passed ({summary['rate'] * 100:.1f}"
                  f"%, 95% CI {lo * 100:.1f}-{hi * 100:.1f}%), {summary['wall_time_s']:.1f} s "
                  f"with {summary['workers']} worker(s): {summary['missions_per_minute']:.1f} "
                  f"missions per minute", highlight=False)
    if "fleet" in summary:
        f = summary["fleet"]
        console.print(f"fleets ({f['trials']} trials): robot-robot contacts {f['contacts']} (in "
                      f"{f['trials_with_contacts']} trials), deadlocks broken {f['deadlocks']}, "
                      f"longest wait {f['max_wait_s']:.1f} s, longest wait on traffic not at "
                      f"work {f['max_traffic_wait_s']:.1f} s", highlight=False)
    if "safety" in summary:
        s = summary["safety"]
        console.print(f"safety ({s['trials']} trials with people): {s['violations']} violations "
                      f"(in {s['trials_with_violations']} trials), smallest true margin "
                      f"{s['min_true_margin_m']} m, strongest contact {s['max_contact_force_n']} "
                      f"N, {s['stops']} protective stops ({s['stopped_s']:.0f} s, "
                      f"{s['held_s']:.0f} s of it with someone inside the standstill S_p)",
                      highlight=False)
    if args.stats:
        console.print(f"simulated time per mission: mean {summary['sim_time_mean_s']:.1f} s, "
                      f"p95 {summary['sim_time_p95_s']:.1f} s", highlight=False)
    for cls, count in sorted(summary["failures"].items(), key=lambda kv: -kv[1]):
        console.print(f"  {cls}: {count}", highlight=False)
    for r in results:
        if not r.ok:
            what = escape(f"{r.mission} seed {r.seed} [{r.failure_class}]: {r.reason}")
            console.print(f"[red]FAILED[/] {what}", highlight=False, markup=True)
            if r.recording:
                console.print(f"    recording: {r.recording}\n    replay: flexbt replay "
                              f"{r.recording}", highlight=False)
            if r.picture:
                console.print(f"    picture of the failure: {r.picture}", highlight=False)
    if args.junit:
        console.print(f"JUnit XML: {args.junit}", highlight=False)


def register(sub: argparse._SubParsersAction) -> None:
    """Add this group's commands to ``flexbt``'s subparsers."""
    p = sub.add_parser("test", help="run .tree missions with expect: as tests, over seeds")
    p.add_argument("paths", nargs="*", help=".tree files or folders (default: trees/)")
    p.add_argument("--seeds", help="N, N..M or N,M,... (default: each mission's seeds:, else "
                   "its seed)")
    p.add_argument("-j", "--jobs", type=non_negative_int, default=0,
                   help="worker processes (default: the number of cores)")
    p.add_argument("--junit", metavar="FILE", help="write JUnit XML")
    p.add_argument("--stats", action="store_true", help="campaign statistics: rate with its 95%% "
                   "interval, simulated time mean and p95, failure classes")
    p.add_argument("--min-rate", type=fraction, help="pass when at least this success rate "
                   "(0..1) is reached, instead of requiring every trial")
    p.add_argument("--ray", metavar="ADDRESS", help="run on a Ray cluster ('local': a local "
                   "Ray instance; needs flexbt[ray])")
    p.add_argument("--record-dir", metavar="DIR", help="where recordings go (default: "
                   "recordings/test-<time>/, or under $FLEXBT_RECORDINGS)")
    p.add_argument("--no-record", action="store_true", help="do not record")
    p.add_argument("--keep-recordings", action="store_true",
                   help="keep every recording (default: only failures')")
    add_skills_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_test)

