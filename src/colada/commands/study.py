"""`colada study serve|analyze|simulate`: the user-study web app and its analysis."""

from __future__ import annotations

import argparse
import os
import secrets
from pathlib import Path

from colada.commands._common import check_destination


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("study", help="user-study web app, simulated study and analysis")
    sub = parser.add_subparsers(dest="study_command", metavar="ACTION", required=True)

    serve = sub.add_parser("serve", help="run the distraction-task web app")
    serve.add_argument(
        "--host", default="127.0.0.1", help="interface to listen on (default: loopback)"
    )
    serve.add_argument("--port", type=int, default=8765)
    serve.add_argument(
        "--db", default="study.sqlite", help="SQLite study database (created if missing)"
    )
    serve.add_argument(
        "--token",
        default=None,
        help="researcher token (default: $COLADA_STUDY_TOKEN or a new random one)",
    )
    serve.add_argument(
        "--store-text",
        action="store_true",
        help="keep typed email text (default: word counts only)",
    )
    serve.set_defaults(func=_serve)

    analyze = sub.add_parser("analyze", help="metrics, questionnaire scores and tests -> tables")
    analyze.add_argument("--db", required=True, help="study database")
    analyze.add_argument("--out", default=None, help="output folder (default: <db>-analysis)")
    analyze.set_defaults(func=_analyze)

    sim = sub.add_parser(
        "simulate", help="run simulated participants through the app, then analyze"
    )
    sim.add_argument("--db", required=True, help="new study database to fill")
    sim.add_argument("--participants", type=int, default=16)
    sim.add_argument(
        "--records",
        default=None,
        help="folder of <agent>_phase<N>.json session records (default: fixtures)",
    )
    sim.add_argument("--seed", type=int, default=0)
    sim.add_argument("--out", default=None, help="analysis folder (default: <db>-analysis)")
    sim.set_defaults(func=_simulate)


def _serve(args: argparse.Namespace) -> int:
    from colada.study.app import create_app
    from colada.study.server import serve
    from colada.study.store import EventStore

    check_destination(args.db, "--db")
    token = args.token or os.environ.get("COLADA_STUDY_TOKEN") or secrets.token_urlsafe(24)
    store = EventStore(args.db, store_text=args.store_text)
    app = create_app(store, token)
    print(f"study app: http://{args.host}:{args.port}/  database: {args.db}")
    print(f"researcher pages: http://{args.host}:{args.port}/admin/login  token: {token}")
    serve(app, args.host, args.port)
    return 0


def _out(db: str, out: str | None) -> Path:
    path = Path(out) if out else Path(f"{Path(db).with_suffix('')}-analysis")
    check_destination(path, "--out", "folder")
    return path


def _analyze(args: argparse.Namespace) -> int:
    from colada.study.analysis import analyze, open_for_analysis, write_analysis

    out = _out(args.db, args.out)
    result = analyze(open_for_analysis(args.db))
    write_analysis(result, out)
    print((out / "tables.md").read_text(), end="")
    print(f"wrote {out}/ (tables as .md, .csv, .tex; results.json)")
    return 0


def _simulate(args: argparse.Namespace) -> int:
    from colada.study.analysis import analyze, write_analysis
    from colada.study.simulate import records_from_folder, simulate_into

    check_destination(args.db, "--db")
    out = _out(args.db, args.out)
    records = records_from_folder(args.records) if args.records else None
    store, result = simulate_into(args.db, args.participants, records, args.seed)
    requests = sum(result.posted.values())
    print(
        f"simulated {len(result.participants)} participants, {len(result.sessions)} sessions, "
        f"{requests} requests"
    )
    write_analysis(analyze(store), out)
    print((out / "tables.md").read_text(), end="")
    print(f"wrote {out}/")
    return 0
