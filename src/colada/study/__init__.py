"""The user-study toolkit: distraction-task web app, event store, questionnaires, statistics.

    from colada.study import EventStore, create_app, analyze, write_analysis
    store = EventStore("study.sqlite")
    app = create_app(store, researcher_token)          # serve with colada.study.server.serve
    link = AgentLink(url, sid, agent_token)            # a running agent reaches the participant
    write_analysis(analyze(store), "results/")         # tables like the seed's Tables 4-6

The web app needs the `study` extra (fastapi, uvicorn, jinja2, python-multipart); the store,
scoring and statistics need only scipy.
"""

from __future__ import annotations

from colada.stats import MeanSE, mean_se
from colada.study.analysis import StudyAnalysis, analyze, open_for_analysis, write_analysis
from colada.study.client import AgentLink
from colada.study.questionnaires import score
from colada.study.stats import PairedTest, paired_test
from colada.study.store import AGENTS, PHASES, EventStore, ReplayError

__all__ = [
    "AGENTS",
    "PHASES",
    "AgentLink",
    "EventStore",
    "MeanSE",
    "PairedTest",
    "ReplayError",
    "StudyAnalysis",
    "analyze",
    "create_app",
    "mean_se",
    "open_for_analysis",
    "paired_test",
    "score",
    "write_analysis",
]


def __getattr__(name: str):  # the web stack is imported only when the app is asked for
    if name == "create_app":
        from colada.study.app import create_app

        return create_app
    raise AttributeError(name)
