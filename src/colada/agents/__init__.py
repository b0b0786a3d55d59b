"""Agents: COLADA, inverse semantics, inarticulate; the simulated user; the safety monitor."""

from colada.agents.agent import STRATEGIES, Agent, AgentConfig
from colada.agents.safety import SafetyLimits, SafetyMonitor
from colada.agents.scenarios import SCENARIOS, Scenario, get_scenario
from colada.agents.session import SessionClock, SessionRecord
from colada.agents.user import SimulatedUser, TerminalUser, UserTiming

__all__ = [
    "SCENARIOS",
    "STRATEGIES",
    "Agent",
    "AgentConfig",
    "SafetyLimits",
    "SafetyMonitor",
    "Scenario",
    "SessionClock",
    "SessionRecord",
    "SimulatedUser",
    "TerminalUser",
    "UserTiming",
    "get_scenario",
]
