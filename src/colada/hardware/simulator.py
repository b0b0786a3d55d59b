"""franky-sim as a process: a simulated FR3 that speaks Franka's network protocol on loopback.

`franky-sim` (a core dependency: the kitchen loads its FR3 model) serves the libfranka robot
protocol on TCP 1337 and the gripper's on 1338, stepping a MuJoCo FR3 at 1 kHz, so
`franky.Robot("127.0.0.1")` and therefore `FrankyArm` reach it with no code change. This
module starts it in a child process (not a thread: its 1 kHz loop would fight the client for
the interpreter lock, and a process can be killed to rehearse a dropped connection), waits
until it listens, and stops it.

What it is not: it enforces no joint, velocity or torque limits, never raises Franka's
reflexes or motion errors, and reports the commanded joint torques where the real robot
reports an external torque estimate (`tau_ext_hat_filtered`). The adapter's own limits are
what keeps a simulated (and a real) arm in bounds; see docs/hardware.md.

Run by hand: `python -m colada.hardware.simulator [--host 127.0.0.1]` (or franky-sim's own
`franky-sim` command, which starts at its own joint pose).
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Sequence

from colada.errors import HardwareError
from colada.hardware.config import HOME_JOINTS

READY = "franky-sim ready"
ROBOT_PORT = 1337


def port_open(host: str, port: int = ROBOT_PORT, timeout_s: float = 0.2) -> bool:
    """Whether something accepts TCP connections on host:port."""
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return True
    except OSError:
        return False


class FrankySimServer:
    """A franky-sim FR3 (with the Franka Hand) in a child process, on `host`.

    `start()` returns once the server listens; `stop()` ends it (SIGTERM, then SIGKILL);
    `kill()` ends it at once, as a cable pulled out. The arm starts at `start_q` with the
    gripper `start_width` open. A context manager.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        *,
        start_q: Sequence[float] = HOME_JOINTS,
        start_width: float = 0.08,
        startup_timeout_s: float = 60.0,
    ) -> None:
        if not host.startswith("127."):
            raise HardwareError(f"franky-sim serves on loopback (127.x.y.z) only, got {host}")
        if len(start_q) != 7:
            raise HardwareError(f"start_q needs 7 joint angles, got {len(start_q)}")
        self.host = host
        self.start_q = tuple(float(v) for v in start_q)
        self.start_width = float(start_width)
        self.startup_timeout_s = startup_timeout_s
        self._proc: subprocess.Popen[str] | None = None

    @property
    def running(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    @property
    def pid(self) -> int | None:
        return self._proc.pid if self._proc is not None else None

    def start(self) -> FrankySimServer:
        if self.running:
            return self
        if port_open(self.host):
            raise HardwareError(
                f"something already listens on {self.host}:{ROBOT_PORT} (another franky-sim?)"
            )
        cmd = [
            sys.executable,
            "-m",
            "colada.hardware.simulator",
            "--host",
            self.host,
            "--q",
            *(repr(v) for v in self.start_q),
            "--width",
            repr(self.start_width),
        ]
        env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "1")}
        self._proc = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env
        )
        deadline = time.monotonic() + self.startup_timeout_s
        lines: list[str] = []
        assert self._proc.stdout is not None
        while time.monotonic() < deadline:
            line = self._proc.stdout.readline()
            if not line:  # the process ended
                break
            lines.append(line.rstrip())
            if line.startswith(READY):
                return self
        self.stop()
        tail = "; ".join(lines[-3:]) or "no output"
        raise HardwareError(f"franky-sim did not start on {self.host}: {tail}")

    def stop(self) -> None:
        """End the server and wait for it (SIGTERM, SIGKILL after 5 s)."""
        proc, self._proc = self._proc, None
        if proc is None:
            return
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(5.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5.0)
        if proc.stdout is not None:
            proc.stdout.close()

    def kill(self) -> None:
        """End the server at once, without a goodbye to the client (a dropped connection)."""
        if self._proc is not None and self._proc.poll() is None:
            self._proc.send_signal(signal.SIGKILL)
            self._proc.wait(5.0)
        self.stop()

    def __enter__(self) -> FrankySimServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


def serve(host: str, start_q: Sequence[float], start_width: float) -> None:
    """Run franky-sim's MuJoCo FR3 on `host` until SIGTERM (the child process's body)."""
    try:
        from franky_sim import SimulationServer
        from franky_sim.mujoco_simulator import MujocoSimulator
    except ImportError as e:
        raise HardwareError(f"franky-sim does not load ({e})") from None
    stop = {"now": False}

    def _stop(*_: object) -> None:
        stop["now"] = True

    signal.signal(signal.SIGTERM, _stop)
    with MujocoSimulator() as sim:
        sim.add_robot(initial_q=tuple(start_q), initial_hand_width=start_width)
        with SimulationServer(sim, hostname_candidates=[host]) as server:
            print(f"{READY} on {host}:{ROBOT_PORT}", flush=True)
            while not stop["now"]:
                server.run_once(True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m colada.hardware.simulator")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--q", type=float, nargs=7, default=list(HOME_JOINTS))
    p.add_argument("--width", type=float, default=0.08)
    args = p.parse_args(argv)
    try:
        serve(args.host, args.q, args.width)
    except (HardwareError, OSError) as e:
        print(f"franky-sim: error: {e}", flush=True)
        return 2
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
