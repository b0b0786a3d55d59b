"""The study toolkit driven by the real agents: simulated participants, the three agents, two
phases, through to the full analysis."""

from __future__ import annotations

from colada.agents.demo import DemoOptions, run_demo
from colada.study.analysis import analyze, write_analysis
from colada.study.simulate import simulate_into

TINY = dict(pretrain_steps=20, pretrain_demos=2, learn_steps=10, demos=2, device="cpu")


def test_simulated_study_over_real_agent_sessions(tmp_path):
    cache = tmp_path / "cache"
    made: list[tuple[str, int]] = []

    def record(agent: str, phase: int, index: int) -> dict:
        made.append((agent, phase))
        # Each participant teaches their own COLADA in phase one; phase two reuses it.
        return run_demo(
            DemoOptions(agent=agent, cache=cache / str(index), fresh=phase == 1, **TINY)
        ).to_json()

    store, _ = simulate_into(tmp_path / "study.db", n_participants=2, records=record, seed=0)
    assert {("colada", 1), ("colada", 2), ("inverse-semantics", 1), ("inarticulate", 2)} <= set(
        made
    )
    analysis = analyze(store)
    by = {(r["agent"], r["phase"]): r for r in analysis.rows}
    assert by[("colada", 1)]["interruptions"] == 1 and by[("colada", 2)]["interruptions"] == 0
    assert (
        by[("inverse-semantics", 2)]["interruptions"] == 1
        and by[("inarticulate", 1)]["interruptions"] == 0
    )
    files = {p.name for p in write_analysis(analysis, tmp_path / "out")}
    assert any(name.endswith(".md") for name in files) and any(
        name.endswith(".tex") for name in files
    )
