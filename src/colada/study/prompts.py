"""Synthetic email-writing prompts for the distraction task.

Prompts are drawn from templates with a seed, so a participant's sequence of prompts is
reproducible; names are random pairings of common first and last names, never real contacts.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass

_TOPICS: tuple[tuple[str, tuple[str, ...]], ...] = (
    (
        "Excuses",
        (
            "Explaining inability to attend a {event}, mentioning a prior engagement and regrets.",
            "Apologising for missing the {event} and offering to catch up next week.",
        ),
    ),
    (
        "Device maintenance",
        (
            "Reporting that the {device} on the third floor is broken and asking for a repair date.",
            "Requesting a routine check of the {device} before the end of the month.",
        ),
    ),
    (
        "Local attractions",
        (
            "Asking about opening hours and group tickets for the {place}.",
            "Requesting recommendations for visiting the {place} with a group of visitors.",
        ),
    ),
    (
        "Scheduling",
        (
            "Proposing three time slots for a meeting about the {project} and asking which works.",
            "Asking to move the {project} review to the following Thursday.",
        ),
    ),
    (
        "Thanks",
        (
            "Thanking the recipient for their help with the {project} and mentioning a concrete result.",
            "Thanking the team for organising the {event}.",
        ),
    ),
    (
        "Supplies",
        (
            "Ordering more {supply} for the office and asking about delivery times.",
            "Asking whether the {supply} order placed last week has shipped.",
        ),
    ),
)
_FILL = {
    "event": (
        "pre-wedding dinner",
        "team lunch",
        "retirement party",
        "quarterly workshop",
        "book club evening",
    ),
    "device": ("printer", "coffee machine", "projector", "badge reader", "dishwasher"),
    "place": ("botanical garden", "science museum", "harbour boat tour", "old town walking tour"),
    "project": ("website redesign", "budget plan", "spring newsletter", "inventory audit"),
    "supply": ("printer paper", "whiteboard markers", "notebooks", "coffee filters"),
}
_FIRST = (
    "Alex",
    "Jordan",
    "Casey",
    "Morgan",
    "Riley",
    "Taylor",
    "Jamie",
    "Avery",
    "Quinn",
    "Drew",
    "Robin",
    "Sam",
    "Parker",
    "Reese",
    "Kendall",
    "Skyler",
)
_LAST = (
    "Lindqvist",
    "Moreau",
    "Okafor",
    "Tanaka",
    "Varga",
    "Castillo",
    "Brennan",
    "Novak",
    "Halvorsen",
    "Delacroix",
    "Mensah",
    "Kowalczyk",
)
_DEPARTMENTS = (
    "Facilities",
    "Event Planning",
    "Human Resources",
    "Purchasing",
    "Visitor Services",
    "Finance",
    "Communications",
    "IT Support",
)


@dataclass(frozen=True)
class EmailPrompt:
    """One email to write: what it is about, to whom, from whom."""

    prompt_id: str
    topic: str
    description: str
    recipient: str
    department: str
    sender: str

    def to_dict(self) -> dict[str, str]:
        return asdict(self)


def email_prompt(seed: int, index: int) -> EmailPrompt:
    """The `index`-th prompt of the sequence that `seed` fixes."""
    rng = random.Random(f"colada-email:{seed}:{index}")
    topic, descriptions = rng.choice(_TOPICS)
    description = rng.choice(descriptions)
    for slot, options in _FILL.items():
        description = description.replace("{" + slot + "}", rng.choice(options))
    return EmailPrompt(
        prompt_id=f"{seed:x}-{index}",
        topic=topic,
        description=description,
        recipient=f"{rng.choice(_FIRST)} {rng.choice(_LAST)}",
        department=rng.choice(_DEPARTMENTS),
        sender=rng.choice(_FIRST),
    )


def count_words(text: str) -> int:
    """Whitespace-separated words, the unit of the normalized word count."""
    return len(text.split())
