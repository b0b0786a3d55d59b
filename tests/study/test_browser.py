"""The participant's page in a real browser (Playwright driving Debian's chromium)."""

from __future__ import annotations

import json
import shutil
import tempfile
from collections.abc import Iterator

import httpx
import pytest

from .conftest import LiveStudy, get, nonce, post

sync_api = pytest.importorskip("playwright.sync_api")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
if shutil.which(CHROMIUM) is None:
    pytest.skip(
        "Debian's chromium is not installed (apt-get install chromium)", allow_module_level=True
    )

ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def browser_context() -> Iterator[object]:
    with sync_api.sync_playwright() as p, tempfile.TemporaryDirectory() as profile:
        # Playwright manages --user-data-dir itself: a persistent context on a fresh folder.
        context = p.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, headless=True, args=ARGS
        )
        context.set_default_timeout(15_000)
        yield context
        context.close()


def test_participant_email_interruption_questionnaire(
    live: LiveStudy, browser_context: object
) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid, "colada", 1)
    base = f"{live.url}/api/sessions/{sid}"
    for seq, kind in ((1, "start"), (2, "task_start")):
        assert (
            post(f"{base}/events", agent, {"seq": seq, "nonce": nonce(), "type": kind}).status_code
            == 200
        )

    page = browser_context.new_page()  # type: ignore[attr-defined]
    page.on("dialog", lambda d: d.accept())
    page.goto(f"{live.url}/join/{token}")
    page.wait_for_selector("body[data-ready='1']")
    assert page.url.endswith("/task")
    assert page.inner_text("#prompt-topic").strip() != ""
    assert page.inner_text("#prompt-recipient").strip() != ""

    # Write and send an email.
    page.fill("#subject", "Cannot attend the dinner")
    page.fill("#body", "Dear colleague, I am sorry but I have a prior engagement on Friday.")
    page.click("#send")
    # Locator waits, not wait_for_function: that evaluates a string, which the pages' CSP refuses.
    sync_api.expect(page.locator("#sent-count")).to_have_text("1")
    assert page.inner_text("#status") == "Email sent."
    assert page.input_value("#subject") == ""

    # Take a break and come back; pause and resume.
    page.click("#break")
    assert page.is_visible("#break-overlay") and page.is_disabled("#subject")
    page.click("#break-end")
    page.click("#pause")
    assert page.inner_text("#pause") == "Resume"
    page.click("#pause")
    page.evaluate(
        "window.dispatchEvent(new Event('blur')); window.dispatchEvent(new Event('focus'))"
    )

    # The robot asks for a demonstration; the participant answers on the page.
    r = post(
        f"{base}/interruptions",
        agent,
        {
            "seq": 3,
            "nonce": nonce(),
            "kind": "demonstrate",
            "text": "Could you show me how to place the lettuce?",
        },
    )
    iid = r.json()["iid"]
    card = page.wait_for_selector(".interruption")
    assert "place the lettuce" in card.inner_text()
    page.fill(".interruption .answer", "Yes, give me a minute")
    page.click(".interruption .answer-send")
    page.wait_for_selector(".interruption", state="detached")
    answer = get(f"{base}/interruptions/{iid}", agent).json()
    assert answer["status"] == "answered" and answer["answer"] == "Yes, give me a minute"
    post(f"{base}/interruptions/{iid}/resolve", agent, {"seq": 4, "nonce": nonce()})
    post(f"{base}/events", agent, {"seq": 5, "nonce": nonce(), "type": "end"})

    # The questionnaires appear once the session has ended.
    page.click("a.survey-link")
    page.wait_for_selector("body[data-ready='1']")
    assert "instrument=nasa_tlx" in page.url
    page.fill("input[name='mental']", "80")  # a range input accepts fill
    for box in page.query_selector_all("fieldset.pair"):
        box.query_selector("input[type=radio]").check()
    page.click("#submit")
    page.wait_for_url("**instrument=sus")
    page.wait_for_selector("body[data-ready='1']")
    page.click("#submit")  # nothing answered yet
    assert "Please answer every item (10 left)" in page.inner_text("#form-error")
    for i in range(1, 11):
        page.check(f"input[name='q{i}'][value='4']")
    page.click("#submit")
    page.wait_for_url("**instrument=godspeed")

    # FINISH ends the email task.
    page.goto(f"{live.url}/task")
    page.wait_for_selector("body[data-ready='1']")
    page.click("#finish")
    page.wait_for_selector("#finish-overlay", state="visible")
    sync_api.expect(page.locator(".survey-link")).to_have_count(1)  # godspeed left
    page.close()

    events = live.store.rows("events", pid)
    kinds = [e["type"] for e in events]
    for expected in (
        "load",
        "prompt_shown",
        "email_sent",
        "break_start",
        "break_end",
        "pause",
        "resume",
        "blur",
        "focus",
        "interruption_shown",
        "interruption_answer",
        "questionnaire",
        "finish",
    ):
        assert expected in kinds, expected
    page_events = [e for e in events if e["source"] == "participant"]
    seqs = [e["seq"] for e in page_events]
    assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)  # in order, none lost twice
    assert all(e["client_t"] is not None and e["server_t"] > 0 for e in page_events)
    email = json.loads(next(e for e in events if e["type"] == "email_sent")["data"])
    assert email["subject_words"] == 4 and email["body_words"] == 13
    shown = live.store.interruption(iid)
    assert shown["shown_t"] is not None and shown["answered_t"] >= shown["shown_t"]
    scores = {
        q["instrument"]: json.loads(q["scores"]) for q in live.store.rows("questionnaires", pid)
    }
    assert scores["sus"] == {"sus": 50.0, "sus_centred": 0.0}  # all 4s: odd 3 x 5, even 1 x 5
    assert (
        scores["nasa_tlx"]["mental"] == 80
        and sum(
            scores["nasa_tlx"][f"weight_{k}"]
            for k in ("mental", "physical", "temporal", "performance", "effort", "frustration")
        )
        == 15
    )


def test_researcher_login_and_admin_page(live: LiveStudy, browser_context: object) -> None:
    pid, _ = live.participant()
    page = browser_context.new_page()  # type: ignore[attr-defined]
    response = page.goto(f"{live.url}/admin")
    assert response is not None and response.status == 401
    page.goto(f"{live.url}/admin/login")
    page.fill("#token", "not-the-token")
    page.click("button[type=submit]")
    assert "401" in page.content()
    page.goto(f"{live.url}/admin/login")
    page.fill("#token", live.token)
    page.click("button[type=submit]")
    page.wait_for_url("**/admin")
    assert pid in page.inner_text("body")
    page.click("#new-participant")
    sync_api.expect(page.locator("#new-participant-out")).to_contain_text("join_url")
    # The page's own buttons carry the CSRF token; log out ends the session on the server.
    page.click("#logout")
    page.wait_for_url("**/admin/login")
    response = page.goto(f"{live.url}/admin")
    assert response is not None and response.status == 401
    page.close()


def test_ranking_page_names_robots_by_label(live: LiveStudy, browser_context: object) -> None:
    import re

    from colada.study.store import AGENTS

    pid, token = live.participant()
    for _ in AGENTS:  # the participant's phase-two sessions, in their counterbalanced order
        made = live_session_next(live, pid, 2)
        base = f"{live.url}/api/sessions/{made['sid']}"
        for seq, kind in ((1, "start"), (2, "end")):
            post(
                f"{base}/events", made["agent_token"], {"seq": seq, "nonce": nonce(), "type": kind}
            )
    labels = live.store.condition_of(pid)["labels"]
    page = browser_context.new_page()  # type: ignore[attr-defined]
    page.goto(f"{live.url}/join/{token}")
    page.wait_for_selector("body[data-ready='1']")
    page.click("a.survey-link >> text=Compare the robots")
    page.wait_for_selector("body[data-ready='1']")
    html = page.content()
    assert not re.search("|".join(AGENTS), html, re.IGNORECASE), "the ranking page names an agent"
    names = page.eval_on_selector_all("select", "els => els.map(e => e.name)")
    assert len(names) == 21 and {n.split(":", 2)[2] for n in names} == {
        "Robot A",
        "Robot B",
        "Robot C",
    }
    rank = {labels["colada"]: "1", labels["inverse-semantics"]: "2", labels["inarticulate"]: "3"}
    for name in names:
        page.select_option(f"select[name='{name}']", rank[name.split(":", 2)[2]])
    page.click("#submit")
    page.wait_for_url("**/task")
    page.close()
    (row,) = [r for r in live.store.rows("questionnaires", pid) if r["instrument"] == "ranking"]
    assert json.loads(row["responses"])["helpful"] == {label: int(r) for label, r in rank.items()}
    assert json.loads(row["scores"])["comparative_colada"] == 1.0  # 4 x (+1) + 3 x (-1)


def live_session_next(live: LiveStudy, pid: str, phase: int) -> dict[str, str]:
    """Register the participant's next session (the agent comes from their order)."""
    r = httpx.post(
        f"{live.url}/admin/sessions", headers=live.admin, json={"pid": pid, "phase": phase}
    )
    r.raise_for_status()
    return r.json()
