"""Recording several teleoperated takes: successful ones are kept, in a real kitchen env."""

from __future__ import annotations

import pytest

from colada.cli import main
from colada.envs import EnvOptions, make_env
from colada.teleop import ScriptedTeleop
from colada.teleop.record import record_teleop_episodes


def test_takes_are_recorded_until_enough_succeed():
    env = make_env("kitchen", "add-cheese", EnvOptions(action_noise=0.05))
    teleop = ScriptedTeleop(env)
    takes = []
    episodes = record_teleop_episodes(
        env, teleop, 2, env.task.max_steps, seed=10, on_take=lambda kept, ok: takes.append(ok)
    )
    env.close()
    assert len(episodes) == 2 and all(e.success for e in episodes)
    assert takes.count(True) == 2


def test_spacemouse_without_a_lab_file_is_a_one_line_error(tmp_path, capsys):
    code = main(
        [
            "record",
            "--suite",
            "kitchen",
            "--task",
            "add-ham",
            "--episodes",
            "1",
            "--out",
            str(tmp_path / "x.hdf5"),
            "--teleop",
            "spacemouse",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "--lab" in err and err.count("\n") == 1


def test_a_teleoperator_that_never_succeeds_is_reported():
    from colada.errors import ColadaError

    env = make_env("kitchen", "add-cheese", EnvOptions())
    teleop = ScriptedTeleop(env.scene, skill="add-ham")  # does the wrong step
    with pytest.raises(ColadaError, match="takes succeeded"):
        record_teleop_episodes(env, teleop, 1, 40, seed=3, max_attempts=2)
    env.close()
