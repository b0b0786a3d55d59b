"""A simulated study (simulated participants, three agents, two phases) through to the analysis."""

from __future__ import annotations

import csv
import json
import secrets
from collections.abc import Iterator
from pathlib import Path

import pytest

from colada.cli import main
from colada.errors import StudyError
from colada.study.analysis import analyze, write_analysis
from colada.study.app import create_app
from colada.study.metrics import session_metrics
from colada.study.participant import ParticipantModel
from colada.study.records import fixture_record, records_from_folder, validate_record
from colada.study.server import serve_in_thread
from colada.study.simulate import SimClock, simulate_study
from colada.study.store import AGENTS, EventStore

N = 6


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[EventStore, Path]]:
    folder = tmp_path_factory.mktemp("sim")
    clock = SimClock()
    store = EventStore(folder / "study.sqlite", clock=clock)
    token = secrets.token_urlsafe(24)
    with serve_in_thread(create_app(store, token)) as url:
        result = simulate_study(url, token, clock, N, seed=3)
    assert len(result.participants) == N and len(result.sessions) == N * 6
    yield store, folder


def test_fixture_records_follow_the_seed_pattern() -> None:
    for phase in (1, 2):
        for agent in AGENTS:
            validate_record(fixture_record(agent, phase, 0))
    c1, c2 = fixture_record("colada", 1), fixture_record("colada", 2)
    assert c1["interruptions"] == 2 and {e["kind"] for e in c1["interruption_events"]} == {
        "demonstrate",
        "do-step",
    }
    assert c2["interruptions"] == 0 and c1["total_time_s"] > 1.8 * c2["total_time_s"]
    assert [fixture_record("inverse-semantics", p)["interruptions"] for p in (1, 2)] == [1, 1]
    mute = fixture_record("inarticulate", 1)
    assert mute["interruptions"] == 0 and not mute["task_success"]
    assert "failed" in {s["outcome"] for s in mute["steps"]}
    with pytest.raises(StudyError, match="t_start"):
        validate_record({**c1, "interruption_events": [{"kind": "ask", "t_start": 5, "t_end": 1}]})
    with pytest.raises(StudyError, match="task_time_s"):
        validate_record({k: v for k, v in c1.items() if k != "task_time_s"})


def test_event_metrics_reproduce_the_session_records(study: tuple[EventStore, Path]) -> None:
    store, _ = study
    metrics, notes = session_metrics(store)
    assert notes == [] and len(metrics) == N * 6
    records = {s["sid"]: json.loads(s["record_json"]) for s in store.rows("sessions")}
    for m in metrics:
        rec = records[m.sid]
        # Times measured from the server's event timestamps match the agent's own record.
        assert m.total_time == pytest.approx(rec["total_time_s"], abs=1e-3)
        assert m.task_time == pytest.approx(rec["task_time_s"], abs=1e-3)
        assert m.interruptions == rec["interruptions"]
        assert 0 < m.interface_ratio <= 100
    for pid in {m.pid for m in metrics}:
        mine = [m for m in metrics if m.pid == pid]
        # Emails sent while a robot worked alone are most, not all, of a participant's emails.
        assert 0.8 < sum(m.normalized_completed_emails for m in mine) <= 1.0 + 1e-9
        assert 0.8 < sum(m.normalized_words for m in mine) <= 1.0 + 1e-9


def test_analysis_tables_and_tests(study: tuple[EventStore, Path]) -> None:
    store, folder = study
    result = analyze(store)
    s = result.summary
    assert s[1]["colada"]["interruptions"].mean == 2 and s[2]["colada"]["interruptions"].mean == 0
    assert (
        s[1]["inverse-semantics"]["interruptions"].mean
        == 1
        == s[2]["inverse-semantics"]["interruptions"].mean
    )
    assert s[1]["colada"]["total_time"].mean > s[2]["colada"]["total_time"].mean
    assert s[2]["colada"]["interface_ratio"].mean > s[1]["colada"]["interface_ratio"].mean + 30
    comparative = {a: s[2][a]["comparative"].mean for a in AGENTS}
    assert comparative["inarticulate"] < min(
        comparative["colada"], comparative["inverse-semantics"]
    )
    assert sum(comparative.values()) == pytest.approx(0.0)  # each ranking sums to zero
    assert s[1]["inarticulate"]["comparative"].n == 0  # ranked in phase two only
    assert all(s[p][a]["sus"].n == N for p in (1, 2) for a in AGENTS)
    ratio = next(
        t
        for t in result.tests
        if t["metric"] == "interface_ratio" and t["comparison"] == "COLADA, Phase Two vs Phase One"
    )
    assert ratio["n"] == N and ratio["p"] < 0.01 and ratio["test"] in ("paired-t", "wilcoxon")
    files = write_analysis(result, folder / "out")
    names = {f.name for f in files}
    for stem in ("table4_objective", "table5_subjective", "table6_interface"):
        assert {f"{stem}.md", f"{stem}.csv", f"{stem}.tex"} <= names
    md = (folder / "out" / "table4_objective.md").read_text()
    assert "| **Phase One** |" in md and "| COLADA | 2.00 ± 0.00 |" in md
    tex = (folder / "out" / "table4_objective.tex").read_text()
    assert "\\multicolumn{6}{c}{Phase Two}" in tex and "$0.00 \\pm 0.00$" in tex
    rows = list(csv.DictReader((folder / "out" / "table6_interface.csv").open()))
    assert [r["agent"] for r in rows] == ["COLADA", "Inverse Semantics", "Inarticulate"]
    assert float(rows[0]["Phase Two mean"]) == pytest.approx(s[2]["colada"]["interface_ratio"].mean)
    results = json.loads((folder / "out" / "results.json").read_text())
    assert results["n_participants"] == N and len(results["tests"]) == len(result.tests)


def test_cli_simulate_and_analyze(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "records"
    folder.mkdir()
    for agent in AGENTS:
        for phase in (1, 2):
            recs = [fixture_record(agent, phase, i, seed=9) for i in range(2)]
            (folder / f"{agent}_phase{phase}.json").write_text(json.dumps(recs))
    assert records_from_folder(folder)("colada", 1, 3) == fixture_record("colada", 1, 1, seed=9)
    db = tmp_path / "cli.sqlite"
    assert (
        main(
            ["study", "simulate", "--db", str(db), "--participants", "3", "--records", str(folder)]
        )
        == 0
    )
    assert "| COLADA |" in capsys.readouterr().out
    assert main(["study", "analyze", "--db", str(db), "--out", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "tables.md").is_file()
    assert main(["study", "simulate", "--db", str(db)]) == 2  # never mixes into an existing study
    assert main(["study", "analyze", "--db", str(tmp_path / "missing.sqlite")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "missing.sqlite: no such study database" in err[-1]


def test_participant_model_validation() -> None:
    with pytest.raises(StudyError, match="typing_wpm"):
        ParticipantModel(typing_wpm=0)
