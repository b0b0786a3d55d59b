"""`colada study analyze`: metrics, questionnaire scores and paired tests -> tables.

Tables follow the seed's layout: agent rows in phase blocks, mean ± SE cells (Tables 4 and 5),
and the interface time ratio with one column per phase (Table 6). Each is written as
Markdown, CSV and LaTeX; `results.json` holds every number.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from colada.errors import StudyError
from colada.io import write_bytes_atomic, write_json_atomic
from colada.stats import MeanSE, mean_se
from colada.study.metrics import session_metrics
from colada.study.stats import PairedTest, paired_test
from colada.study.store import AGENTS, PHASES, EventStore

AGENT_NAMES = {
    "colada": "COLADA",
    "inverse-semantics": "Inverse Semantics",
    "inarticulate": "Inarticulate",
}
PHASE_NAMES = {1: "Phase One", 2: "Phase Two"}

OBJECTIVE: tuple[tuple[str, str], ...] = (
    ("interruptions", "Interruption Count"),
    ("normalized_completed_emails", "Normalized Completed Email Count"),
    ("normalized_words", "Normalized Word Count"),
    ("total_time", "Total Time"),
    ("task_time", "Task Time"),
)
SUBJECTIVE: tuple[tuple[str, str], ...] = (
    ("sus_centred", "SUS"),
    ("sus", "SUS (0-100)"),
    ("anthropomorphism", "Anthropomorphism"),
    ("likeability", "Likeability"),
    ("animacy", "Animacy"),
    ("perceived_intelligence", "Perceived Intelligence"),
    ("perceived_safety", "Perceived Safety"),
    ("tlx_raw", "NASA-TLX (raw)"),
    ("tlx_weighted", "NASA-TLX (weighted)"),
    ("comparative", "Comparative"),
)
INTERFACE = (("interface_ratio", "Interface Time Ratio"),)
ALL_METRICS = OBJECTIVE + SUBJECTIVE + INTERFACE


@dataclass
class StudyAnalysis:
    """Everything `analyze` computes: per-session values, summaries, tests and notes."""

    rows: list[dict[str, Any]]
    summary: dict[int, dict[str, dict[str, MeanSE]]]
    tests: list[dict[str, Any]]
    notes: list[str] = field(default_factory=list)


def subjective_scores(store: EventStore) -> dict[tuple[str, str, int], dict[str, float]]:
    """(pid, agent, phase) -> questionnaire scores, comparative included."""
    out: dict[tuple[str, str, int], dict[str, float]] = {}
    for row in store.rows("questionnaires"):
        scores = json.loads(row["scores"])
        pid, phase = row["pid"], int(row["phase"])
        if row["instrument"] == "ranking":
            for agent in AGENTS:
                if f"comparative_{agent}" in scores:
                    out.setdefault((pid, agent, phase), {})["comparative"] = scores[
                        f"comparative_{agent}"
                    ]
            continue
        target = out.setdefault((pid, row["agent"], phase), {})
        if row["instrument"] == "nasa_tlx":
            target["tlx_raw"], target["tlx_weighted"] = scores["raw"], scores["weighted"]
        else:
            target.update({k: v for k, v in scores.items() if not k.endswith("_sum")})
    return out


def analyze(store: EventStore, alpha: float = 0.05) -> StudyAnalysis:
    """Compute the study's tables and tests from one database."""
    metrics, notes = session_metrics(store)
    subjective = subjective_scores(store)
    rows: dict[tuple[str, str, int], dict[str, Any]] = {}
    for m in metrics:
        rows[(m.pid, m.agent, m.phase)] = m.to_dict()
    for key, scores in subjective.items():
        base = rows.setdefault(key, {"pid": key[0], "agent": key[1], "phase": key[2]})
        base.update(scores)
    ordered = sorted(rows.values(), key=lambda r: (r["phase"], AGENTS.index(r["agent"]), r["pid"]))
    if not ordered:
        raise StudyError("study database has no complete sessions and no questionnaires to analyze")

    summary: dict[int, dict[str, dict[str, MeanSE]]] = {}
    for phase in PHASES:
        for agent in AGENTS:
            mine = [r for r in ordered if r["phase"] == phase and r["agent"] == agent]
            summary.setdefault(phase, {})[agent] = {
                key: mean_se([r[key] for r in mine if key in r]) for key, _ in ALL_METRICS
            }

    def values(agent: str, phase: int, key: str) -> dict[str, float]:
        return {
            r["pid"]: float(r[key])
            for r in ordered
            if r["agent"] == agent and r["phase"] == phase and key in r
        }

    tests: list[dict[str, Any]] = []
    comparisons: list[tuple[str, tuple[str, int], tuple[str, int]]] = []
    for phase in PHASES:
        for i, a in enumerate(AGENTS):
            for b in AGENTS[i + 1 :]:
                comparisons.append(
                    (
                        f"{AGENT_NAMES[a]} vs {AGENT_NAMES[b]}, {PHASE_NAMES[phase]}",
                        (a, phase),
                        (b, phase),
                    )
                )
    for agent in AGENTS:
        comparisons.append(
            (f"{AGENT_NAMES[agent]}, Phase Two vs Phase One", (agent, 2), (agent, 1))
        )
    for key, label in ALL_METRICS:
        for name, (a, pa), (b, pb) in comparisons:
            va, vb = values(a, pa, key), values(b, pb, key)
            common = sorted(set(va) & set(vb))
            if not va or not vb:
                continue
            if len(common) < 3:
                notes.append(
                    f"{label}, {name}: {len(common)} paired participants, test skipped (needs 3)"
                )
                continue
            result = paired_test([va[p] for p in common], [vb[p] for p in common], alpha)
            tests.append({"metric": key, "label": label, "comparison": name, **result.to_dict()})
    return StudyAnalysis(ordered, summary, tests, notes)


# -- rendering ---------------------------------------------------------------------------------
def _cell(m: MeanSE, latex: bool) -> str:
    if m.n == 0:
        return "N/A"
    if not latex:
        return m.fmt()
    return f"${m.mean:.2f} \\pm {m.se:.2f}$" if math.isfinite(m.se) else f"${m.mean:.2f}$ (n = 1)"


def _num(x: float, digits: int = 3) -> str:
    if isinstance(x, float) and not math.isfinite(x):
        return "—"
    return f"{x:.{digits}g}" if abs(x) < 1e-3 and x != 0 else f"{x:.{digits}f}"


def _phase_table(a: StudyAnalysis, metrics: Sequence[tuple[str, str]], fmt: str) -> str:
    header = ["Agent", *[label for _, label in metrics]]
    lines: list[str] = []
    if fmt == "md":
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for phase in PHASES:
            lines.append(f"| **{PHASE_NAMES[phase]}** |" + " |" * len(metrics))
            for agent in AGENTS:
                cells = [_cell(a.summary[phase][agent][k], False) for k, _ in metrics]
                lines.append("| " + " | ".join([AGENT_NAMES[agent], *cells]) + " |")
    elif fmt == "tex":
        cols = "l" + "c" * len(metrics)
        lines += [f"\\begin{{tabular}}{{{cols}}}", "\\toprule", " & ".join(header) + " \\\\"]
        for phase in PHASES:
            lines += [
                "\\midrule",
                f"\\multicolumn{{{len(header)}}}{{c}}{{{PHASE_NAMES[phase]}}} \\\\",
                "\\midrule",
            ]
            for agent in AGENTS:
                cells = [_cell(a.summary[phase][agent][k], True) for k, _ in metrics]
                lines.append(" & ".join([AGENT_NAMES[agent], *cells]) + " \\\\")
        lines += ["\\bottomrule", "\\end{tabular}"]
    return "\n".join(lines) + "\n"


def _phase_csv(a: StudyAnalysis, metrics: Sequence[tuple[str, str]]) -> list[list[str]]:
    header = ["phase", "agent"]
    for _, label in metrics:
        header += [f"{label} mean", f"{label} se", f"{label} n"]
    rows = [header]
    for phase in PHASES:
        for agent in AGENTS:
            row = [PHASE_NAMES[phase], AGENT_NAMES[agent]]
            for k, _ in metrics:
                m = a.summary[phase][agent][k]
                row += [repr(m.mean), repr(m.se), str(m.n)]
            rows.append(row)
    return rows


def _ratio_table(a: StudyAnalysis, fmt: str) -> tuple[str, list[list[str]]]:
    header = ["Agent", *[f"Interface Time Ratio ({PHASE_NAMES[p]})" for p in PHASES]]
    body = [
        [AGENT_NAMES[agent], *[a.summary[p][agent]["interface_ratio"] for p in PHASES]]
        for agent in AGENTS
    ]
    if fmt == "md":
        text = "| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
        text += "".join(
            "| " + " | ".join([r[0], *[_cell(m, False) for m in r[1:]]]) + " |\n" for r in body
        )
    else:
        text = (
            f"\\begin{{tabular}}{{l{'c' * len(PHASES)}}}\n\\toprule\n"
            + " & ".join(header)
            + " \\\\\n\\midrule\n"
        )
        text += "".join(
            " & ".join([r[0], *[_cell(m, True) for m in r[1:]]]) + " \\\\\n" for r in body
        )
        text += "\\bottomrule\n\\end{tabular}\n"
    csv_rows = [["agent", *[f"{PHASE_NAMES[p]} {s}" for p in PHASES for s in ("mean", "se", "n")]]]
    for r in body:
        csv_rows.append([r[0], *[v for m in r[1:] for v in (repr(m.mean), repr(m.se), str(m.n))]])
    return text, csv_rows


_TEST_HEADER = [
    "Metric",
    "Comparison",
    "n",
    "Shapiro W",
    "Shapiro p",
    "Test",
    "Statistic",
    "Z",
    "p",
    "Effect",
    "Effect size",
]


def _test_cells(t: dict[str, Any]) -> list[str]:
    return [
        t["label"],
        t["comparison"],
        str(t["n"]),
        _num(t["shapiro_w"]),
        _num(t["shapiro_p"]),
        t["test"],
        _num(t["statistic"]),
        _num(t["z"]),
        _num(t["p"]),
        t["effect"],
        _num(t["effect_size"]),
    ]


def _csv_text(rows: list[list[str]]) -> str:
    import io

    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def _finite(obj: Any) -> Any:
    """JSON has no NaN/inf: write them as null."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    if isinstance(obj, MeanSE | PairedTest):
        return _finite(obj.__dict__)
    return obj


def write_analysis(a: StudyAnalysis, out: str | Path) -> list[Path]:
    """Write tables (md, csv, tex), tests and results.json into `out`; returns the files."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []

    def put(name: str, text: str) -> None:
        write_bytes_atomic(out / name, text.encode())
        written.append(out / name)

    for stem, metrics in (("table4_objective", OBJECTIVE), ("table5_subjective", SUBJECTIVE)):
        put(f"{stem}.md", _phase_table(a, metrics, "md"))
        put(f"{stem}.tex", _phase_table(a, metrics, "tex"))
        put(f"{stem}.csv", _csv_text(_phase_csv(a, metrics)))
    md, rows = _ratio_table(a, "md")
    put("table6_interface.md", md)
    put("table6_interface.tex", _ratio_table(a, "tex")[0])
    put("table6_interface.csv", _csv_text(rows))
    test_rows = [_test_cells(t) for t in a.tests]
    put("tests.csv", _csv_text([_TEST_HEADER, *test_rows]))
    put(
        "tests.md",
        "| "
        + " | ".join(_TEST_HEADER)
        + " |\n|"
        + "---|" * len(_TEST_HEADER)
        + "\n"
        + "".join("| " + " | ".join(r) + " |\n" for r in test_rows),
    )
    tex_rows = "".join(" & ".join(c.replace("_", "\\_") for c in r) + " \\\\\n" for r in test_rows)
    put(
        "tests.tex",
        f"\\begin{{tabular}}{{ll{'r' * (len(_TEST_HEADER) - 2)}}}\n\\toprule\n"
        + " & ".join(_TEST_HEADER)
        + " \\\\\n\\midrule\n"
        + tex_rows
        + "\\bottomrule\n\\end{tabular}\n",
    )
    put("sessions.csv", _csv_text(_rows_csv(a.rows)))
    results = {
        "summary": {
            str(p): {agent: {k: v.__dict__ for k, v in m.items()} for agent, m in by_agent.items()}
            for p, by_agent in a.summary.items()
        },
        "tests": a.tests,
        "notes": a.notes,
        "n_participants": len({r["pid"] for r in a.rows}),
    }
    write_json_atomic(out / "results.json", _finite(results))
    written.append(out / "results.json")
    tables = "".join(
        f"## {title}\n\n{(out / name).read_text()}\n"
        for title, name in (
            ("Objective metrics (seed Table 4)", "table4_objective.md"),
            ("Subjective metrics (seed Table 5)", "table5_subjective.md"),
            ("Interface time ratio (seed Table 6)", "table6_interface.md"),
            ("Paired tests", "tests.md"),
        )
    )
    if a.notes:
        tables += "## Notes\n\n" + "".join(f"- {n}\n" for n in a.notes)
    put("tables.md", tables)
    return written


def _rows_csv(rows: list[dict[str, Any]]) -> list[list[str]]:
    keys = ["pid", "agent", "phase", *[k for k, _ in ALL_METRICS]]
    return [keys, *[[str(r.get(k, "")) for k in keys] for r in rows]]


def open_for_analysis(db: str | Path) -> EventStore:
    """Open an existing study database; a missing file is an error, not a new empty study."""
    path = Path(db)
    if not path.is_file():
        raise StudyError(f"{path}: no such study database")
    return EventStore(path)
