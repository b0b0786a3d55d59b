"""`colada plan` and `colada chat`."""

from __future__ import annotations

import io
import json

from colada.cli import main


def test_plan_json(capsys):
    assert (
        main(
            [
                "plan",
                "--domain",
                "kitchen",
                "--text",
                "bread, butter, ham, mustard, bread",
                "--without",
                "spread-butter",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert [s["skill"] for s in out["steps"]] == [
        "place-bottom-bread",
        None,
        "add-ham",
        None,
        "place-top-bread",
    ]
    assert out["steps"][1]["text"] == "spread butter on the bread"
    assert all(isinstance(s["similarity"], float) for s in out["steps"])


def test_plan_text_and_missing_slots(capsys):
    assert main(["plan", "--domain", "machine-shop", "--text", "drill 4 holes"]) == 0
    out = capsys.readouterr().out
    assert "drill a hole in the part -> drill-hole" in out
    assert "missing for step 1: diameter_mm" in out


def test_plan_unknown_domain_exits_2_with_one_line(capsys):
    assert main(["plan", "--domain", "pantry", "--text", "x"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown domain 'pantry'" in err


def test_plan_unreachable_llm_without_fallback_exits_2(capsys):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        url = f"http://127.0.0.1:{s.getsockname()[1]}/v1"
        code = main(
            [
                "plan",
                "--text",
                "bread",
                "--llm",
                "openai",
                "--llm-url",
                url,
                "--llm-fallback",
                "error",
                "--llm-timeout",
                "1",
                "--llm-retries",
                "0",
            ]
        )
        assert code == 2
        assert "unreachable" in capsys.readouterr().err
        # With the default fallback the rules planner answers, and says so.
        code = main(
            [
                "plan",
                "--text",
                "bread, ham, bread",
                "--llm",
                "openai",
                "--llm-url",
                url,
                "--llm-timeout",
                "1",
                "--llm-retries",
                "0",
                "--json",
            ]
        )
    assert code == 0
    captured = capsys.readouterr()
    assert "warning: used the rules planner" in captured.err
    assert len(json.loads(captured.out)["steps"]) == 3


def test_chat_until_confirmed(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO("bread, cheese, bread\nyes\n"))
    assert main(["chat", "--dialog-only", "--domain", "kitchen"]) == 0
    out = capsys.readouterr().out
    assert "robot:" in out and "you:" in out
    assert '"skill": "add-cheese"' in out


def test_plan_with_skills_file_and_missing_library(tmp_path, capsys):
    skills = tmp_path / "skills.json"
    skills.write_text(
        json.dumps({"add-mustard": "add mustard", "add-ham": "add ham to the sandwich"})
    )
    assert main(["plan", "--text", "ham, mustard, pickles", "--skills", str(skills), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [s["skill"] for s in out["steps"]] == ["add-ham", "add-mustard", None]
    assert main(["plan", "--text", "ham", "--library", str(tmp_path / "nope")]) == 2
    assert "no such library folder" in capsys.readouterr().err
    skills.write_text("[1, 2]")
    assert main(["plan", "--text", "ham", "--skills", str(skills)]) == 2
    assert "expected a JSON object" in capsys.readouterr().err
