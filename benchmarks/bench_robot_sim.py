"""The real-robot path against franky-sim: control rate, command-to-state latency, tracking.

    python benchmarks/bench_robot_sim.py                      # check at 10 Hz + kitchen replay
    python benchmarks/bench_robot_sim.py --task add-ham --dynamics 1.0

Starts franky-sim on 127.0.0.5 (a child process, stopped at the end), runs `colada robot check`'s
sequence through `FrankyArm` (franky-control, Franka's protocol on loopback) with the shipped
franky-sim lab file, then records one scripted FR3-kitchen episode and replays its joint targets
through the adapter at the kitchen's rate. Figures depend on the machine: franky-sim's 1 kHz loop
is a Python process and runs slower than real time on a loaded CPU, which stretches every motion.
"""

from __future__ import annotations

import argparse
import time

from colada.envs.base import EnvOptions
from colada.envs.record import record_demos
from colada.hardware import FrankaScene, FrankyArm, load_lab_config
from colada.hardware.check import run_robot_check
from colada.hardware.config import RobotConfig, sim_config_path
from colada.hardware.replay import replay_joint_episode
from colada.hardware.simulator import FrankySimServer

HOST = "127.0.0.5"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="place-bottom-bread", help="FR3 kitchen task to replay")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--dynamics", type=float, default=0.5, help="franky dynamics factor for the replay"
    )
    p.add_argument("--steps", type=int, default=30, help="joint targets the check streams")
    args = p.parse_args()
    lab = load_lab_config(sim_config_path())
    with FrankySimServer(HOST):
        report = run_robot_check(lab, HOST, stream_steps=args.steps)
    for row in report.rows:
        print(f"{'pass' if row.ok else 'FAIL'}  {row.name:16s} {row.detail}")
    for k, v in report.figures.items():
        print(f"  {k:28s} {v:.4g}")
    demos = record_demos("kitchen", args.task, 1, EnvOptions(), seed=args.seed)
    actions = demos.episodes[0].actions
    cfg = RobotConfig.model_validate(
        {
            **lab.robot.model_dump(),
            "ip": HOST,
            "policy_hz": float(demos.fps),
            "max_joint_step_rad": 0.1,
            "relative_dynamics_factor": args.dynamics,
            "workspace": {"low": [0.2, -0.4, 0.0], "high": [0.8, 0.4, 0.6]},
        }
    )
    with FrankySimServer(HOST, start_q=actions[0, :7]):
        scene = FrankaScene(cfg, FrankyArm(HOST, realtime=False))
        t0 = time.monotonic()
        try:
            r = replay_joint_episode(scene, actions)
        finally:
            scene.close()
    print(
        f"replay {args.task} (seed {args.seed}): {r.steps} joint targets at {r.rate_hz:.2f} Hz "
        f"(episode {demos.fps:g} Hz), dynamics factor {args.dynamics:g}, {r.limited_steps} steps limited; "
        f"max joint error while streaming {r.stream_error_rad:.4f} rad, after settling "
        f"{r.settled_error_rad:.4f} rad; {time.monotonic() - t0:.1f} s"
    )


if __name__ == "__main__":
    main()
