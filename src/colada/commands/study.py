"""`colada study serve|analyze|simulate|withdraw`: the user-study web app and its analysis."""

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
        "--base-url",
        help="the address participants use, e.g. https://study.example.org (join links are built "
        "from it; https makes cookies Secure). Default: http://HOST:PORT",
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

    withdraw = sub.add_parser("withdraw", help="delete everything stored about a participant")
    withdraw.add_argument("pid", help="the participant's pseudonym (P-xxxxxxxx)")
    withdraw.add_argument("--db", required=True, help="study database")
    withdraw.set_defaults(func=_withdraw)


def _serve(args: argparse.Namespace) -> int:
    from colada.study.app import create_app
    from colada.study.server import bind, serve
    from colada.study.store import EventStore

    check_destination(args.db, "--db")
    sock = bind(args.host, args.port)  # a port in use fails before the database is made
    token = args.token or os.environ.get("COLADA_STUDY_TOKEN") or secrets.token_urlsafe(24)
    base_url = (args.base_url or f"http://{args.host}:{args.port}").rstrip("/")
    store = EventStore(args.db, store_text=args.store_text)
    app = create_app(store, token, base_url=base_url)
    print(f"study app: {base_url}/  database: {args.db}")
    print(f"researcher pages: {base_url}/admin/login  token: {token}")
    serve(app, sock)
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
    from colada.study.records import records_from_folder
    from colada.study.simulate import simulate_into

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


def _withdraw(args: argparse.Namespace) -> int:
    from colada.errors import StudyError
    from colada.study.store import EventStore

    if not Path(args.db).is_file():
        raise StudyError(f"{args.db}: no such study database")
    removed = EventStore(args.db).withdraw(args.pid)
    what = ", ".join(f"{n} {table.replace('_', ' ')}" for table, n in removed.items())
    print(f"withdrew {args.pid} from {args.db}: removed {what}")
    return 0
