"""`colada robot check`: the bring-up sequence a lab runs first, through `FrankaScene` + `FrankyArm`.

Each check drives the arm through the same code a policy or a teleoperator uses and measures
what happened on the robot's own state (never on what was sent). Figures (control rate,
command-to-state latency, tracking error) are reported, not asserted against a clock: they
depend on the machine. A connection that cannot be made at all is a `HardwareError` (the CLI's
one-line exit 2); anything after that is a row of the table.

Against franky-sim the arm's physics is MuJoCo's and its time runs at whatever rate the server
process reaches (below 1 kHz on a loaded machine), so motions take longer than on the robot.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from pydantic import ValidationError

from colada.errors import ConfigError, HardwareError, SafetyViolation
from colada.hardware.arm import ArmReading
from colada.hardware.config import LabConfig, RobotConfig
from colada.hardware.franka import FrankaScene
from colada.hardware.franky_arm import FrankyArm
from colada.hardware.kinematics import forward_kinematics

HOME_TOL_RAD = 0.01
SETTLED_TOL_RAD = 0.02


@dataclass(frozen=True)
class CheckRow:
    name: str
    ok: bool
    detail: str


@dataclass
class CheckReport:
    host: str
    rows: list[CheckRow] = field(default_factory=list)
    figures: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return bool(self.rows) and all(r.ok for r in self.rows)

    def row(self, name: str) -> CheckRow:
        for r in self.rows:
            if r.name == name:
                return r
        raise KeyError(name)


def _robot(config: RobotConfig, **changes: object) -> RobotConfig:
    try:
        return RobotConfig.model_validate({**config.model_dump(), **changes})
    except ValidationError as e:
        first = e.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "robot"
        raise ConfigError(
            f"robot.{where}: {str(first['msg']).removeprefix('Value error, ')}"
        ) from None


def settle(
    read: Callable[[], ArmReading], timeout_s: float = 5.0, tol_rad: float = 5e-4
) -> ArmReading:
    """Read until no joint has moved more than `tol_rad` over 0.1 s (readings 20 ms apart), or
    `timeout_s` passes; the last reading. Positions, not the velocity estimate: franky-sim's
    light wrist joint chatters at ~0.08 rad/s with an amplitude under 1e-3 rad when held."""
    end = time.monotonic() + timeout_s
    window = [read()]
    while time.monotonic() < end:
        time.sleep(0.02)
        window = [*window[-5:], read()]
        qs = np.stack([r.q for r in window])
        if len(window) == 6 and float((qs.max(0) - qs.min(0)).max()) < tol_rad:
            break
    return window[-1]


class RobotCheck:
    """The bring-up checks on one arm (`host` overrides the configuration's address)."""

    def __init__(self, lab: LabConfig, host: str | None = None, stream_steps: int = 30) -> None:
        robot = lab.robot if host is None else _robot(lab.robot, ip=host)
        self.config = _robot(robot, control="joint_position")
        self.host = self.config.ip
        g = robot.gripper
        self.arm = FrankyArm(
            self.host, g.speed_m_s, g.force_n, g.max_width_m, realtime=robot.realtime
        )
        self.stream_steps = stream_steps
        self.report = CheckReport(self.host)
        self.home = np.asarray(robot.home_joints)

    # -------------------------------------------------------------- helpers
    def _scene(self, **changes: object) -> FrankaScene:
        scene = FrankaScene(_robot(self.config, **changes), self.arm)
        scene.connected = True  # one connection, shared by every check
        return scene

    def _add(self, name: str, ok: bool, detail: str) -> None:
        self.report.rows.append(CheckRow(name, bool(ok), detail))

    def _guard(self, name: str, fn: Callable[[], tuple[bool, str]]) -> None:
        try:
            ok, detail = fn()
        except HardwareError as e:
            ok, detail = False, str(e)
            try:  # leave the arm still and the connection usable for the next check
                self.arm.stop()
                self.arm.recover()
            except HardwareError:
                pass
        self._add(name, ok, detail)

    # --------------------------------------------------------------- checks
    def run(self) -> CheckReport:
        """All checks in order; raises `HardwareError` only if the arm cannot be reached."""
        scene = self._scene()
        scene.connect()  # HardwareError: nothing to check
        self._add(
            "connect",
            True,
            f"{self.host}, dynamics factor {self.config.relative_dynamics_factor:g}",
        )
        try:
            for name, fn in (
                ("home", self.check_home),
                ("joint stream", self.check_joint_stream),
                ("latency", self.check_latency),
                ("ee delta", self.check_ee_delta),
                ("gripper", self.check_gripper),
                ("speed limit", self.check_speed_limit),
                ("workspace limit", self.check_workspace_limit),
                ("safety stop", self.check_safety_stop),
                ("reconnect", self.check_reconnect),
            ):
                self._guard(name, fn)
        finally:
            self._guard("shutdown", self.check_shutdown)
        return self.report

    def check_home(self) -> tuple[bool, str]:
        self.arm.move_joints(self.home, wait=True)
        r = settle(self.arm.read)
        err = float(np.abs(r.q - self.home).max())
        self.report.figures["home_error_rad"] = err
        return err <= HOME_TOL_RAD, f"max joint error {err:.4f} rad (tol {HOME_TOL_RAD})"

    def _stream_path(self, k: int, n: int) -> np.ndarray:
        """A smooth joint path from home and back: shoulder, elbow and wrist, 0.15 rad peaks."""
        s = np.sin(np.pi * k / (n - 1)) ** 2
        return self.home + s * np.array([0.15, 0.1, 0.0, 0.15, 0.0, -0.1, 0.15])

    def check_joint_stream(self) -> tuple[bool, str]:
        scene = self._scene()
        scene.reset(home=False)
        n = self.stream_steps
        errs, lim = [], 0
        t0 = time.monotonic()
        for k in range(n):
            target = self._stream_path(k, n)
            _, info = scene.step(np.concatenate([target, [-1.0]]))
            lim += bool(info["limited"])
            r = scene._reading
            assert r is not None
            errs.append(float(np.abs(r.q - self._stream_path(max(k - 1, 0), n)).max()))
        elapsed = time.monotonic() - t0
        rate = n / elapsed
        # Settling: the last target stays commanded (the limits may have held it back) until
        # the arm is there or 3 s pass.
        final = self._stream_path(n - 1, n)
        for _ in range(int(3 * self.config.policy_hz)):
            scene.step(np.concatenate([final, [-1.0]]))
            if float(np.abs(scene._reading.q - final).max()) < 0.002:  # type: ignore[union-attr]
                break
        self.arm.wait()
        r = settle(self.arm.read)
        settled = float(np.abs(r.q - final).max())
        f = self.report.figures
        f["control_rate_hz"] = rate
        f["overruns"] = float(scene.rate.overruns)
        f["stream_lag_error_rad"] = max(errs)
        f["stream_settled_error_rad"] = settled
        # The rate is a figure, not a criterion: it says more about the PC than about the arm.
        ok = settled <= SETTLED_TOL_RAD
        return ok, (
            f"{n} targets at {rate:.2f} Hz (policy {self.config.policy_hz:g}), {scene.rate.overruns} "
            f"overruns; while streaming max error to the previous target {max(errs):.3f} rad, "
            f"settled {settled:.4f} rad (tol {SETTLED_TOL_RAD}); {lim} steps limited"
        )

    def check_latency(self, trials: int = 8) -> tuple[bool, str]:
        """Command-to-state latency: from `move` until the state shows the new command (q_d),
        and until the joints themselves have moved 1e-4 rad."""
        to_cmd, to_motion = [], []
        base = settle(self.arm.read).q
        for i in range(trials):
            target = base + np.eye(7)[6] * (0.02 if i % 2 == 0 else 0.0)
            start = self.arm.read()
            t0 = time.perf_counter()
            self.arm.move_joints(target)
            seen_cmd = None
            while time.perf_counter() - t0 < 2.0:
                r = self.arm.read()
                if (
                    seen_cmd is None
                    and r.q_d is not None
                    and np.abs(r.q_d - start.q_d).max() > 1e-7
                ):
                    seen_cmd = time.perf_counter() - t0
                if np.abs(r.q - start.q).max() > 1e-4:
                    to_motion.append(time.perf_counter() - t0)
                    break
            if seen_cmd is not None:
                to_cmd.append(seen_cmd)
            self.arm.wait()
            settle(self.arm.read, 2.0)
        self.arm.move_joints(base, wait=True)
        f = self.report.figures
        ok = len(to_motion) == trials
        if to_cmd:
            f["latency_command_ms_median"] = 1e3 * float(np.median(to_cmd))
            f["latency_command_ms_max"] = 1e3 * float(np.max(to_cmd))
        if to_motion:
            f["latency_motion_ms_median"] = 1e3 * float(np.median(to_motion))
            f["latency_motion_ms_max"] = 1e3 * float(np.max(to_motion))
        return ok, (
            f"{len(to_motion)}/{trials} commands moved the arm; command in the state after "
            f"{f.get('latency_command_ms_median', float('nan')):.1f} ms median, motion after "
            f"{f.get('latency_motion_ms_median', float('nan')):.1f} ms median"
        )

    def check_ee_delta(self, steps: int = 10) -> tuple[bool, str]:
        """Ten steps of +x: the hand reaches the last commanded target along x, keeping its
        orientation. The leash may shorten the commanded path when the arm lags (it is meant to)."""
        scene = self._scene(control="ee_delta")
        scene.reset(home=False)
        start = scene.tcp()
        quat0 = scene._reading.ee_quat.copy()  # type: ignore[union-attr]
        leashed = 0
        for _ in range(steps):
            _, info = scene.step(np.array([1.0, 0.0, 0.0, -1.0]))
            leashed += "leash" in info["limited"]
        target = scene.target
        self.arm.wait()
        r = settle(self.arm.read)
        scene.stop_motion()
        moved = r.ee_pos - start
        miss = float(np.abs(r.ee_pos - target).max()) if target is not None else float("inf")
        want = steps * min(scene.config.action_scale_m, scene.config.max_step_m)
        turn = 2 * np.arccos(min(1.0, abs(float(np.dot(quat0, r.ee_quat)))))
        ok = (
            miss <= 0.01
            and moved[0] >= 0.5 * want
            and np.abs(moved[1:]).max() <= 0.01
            and turn <= 0.05
        )
        self.arm.move_joints(self.home, wait=True)
        return ok, (
            f"+x for {steps} steps ({want * 100:.1f} cm asked, {leashed} steps held by the leash): "
            f"hand moved {np.round(moved * 100, 1).tolist()} cm, {miss * 1000:.1f} mm from the last "
            f"target, orientation changed {turn:.3f} rad"
        )

    def check_gripper(self) -> tuple[bool, str]:
        half = self.arm.max_width / 2
        moved = self.arm.move_gripper(half)
        w_half = self.arm.read().gripper_width
        grasped = self.arm.grasp()
        w_closed = self.arm.read().gripper_width
        released = self.arm.move_gripper(self.arm.max_width)
        w_open = self.arm.read().gripper_width
        ok = (
            moved
            and released
            and abs(w_half - half) < 0.005
            and abs(w_open - self.arm.max_width) < 0.005
        )
        ok = ok and w_closed < 0.01
        return ok, (
            f"move to {half * 1000:.0f} mm: {w_half * 1000:.1f} mm; grasp (empty hand, "
            f"{'held' if grasped else 'nothing held'}): {w_closed * 1000:.1f} mm; release: {w_open * 1000:.1f} mm"
        )

    def check_speed_limit(self, steps: int = 8) -> tuple[bool, str]:
        """A target 0.4 rad away on the shoulder: the adapter moves it `max_joint_step_rad` a step."""
        scene = self._scene()
        scene.reset(home=False)
        step_max = self.config.max_joint_step_rad
        q_prev = scene._reading.q.copy()  # type: ignore[union-attr]
        far = q_prev + np.eye(7)[0] * 0.4
        worst, limited = 0.0, 0
        for _ in range(steps):
            _, info = scene.step(np.concatenate([far, [-1.0]]))
            limited += "speed" in info["limited"]
            q = scene._reading.q  # type: ignore[union-attr]
            worst = max(worst, float(np.abs(q - q_prev).max()))
            q_prev = q.copy()
        settle(self.arm.read)
        self.arm.move_joints(self.home, wait=True)
        ok = limited == steps and worst <= step_max + 0.005
        return ok, (
            f"{limited}/{steps} steps limited; largest measured joint change per step {worst:.3f} rad "
            f"(limit {step_max:g})"
        )

    def check_workspace_limit(self, steps: int = 10) -> tuple[bool, str]:
        """A box whose floor is 3 cm under the hand; ten steps straight down stop at the floor."""
        here = forward_kinematics(self.home)[:3, 3]
        low = here - np.array([0.05, 0.05, 0.03])
        high = here + np.array([0.05, 0.05, 0.05])
        box = {"low": low.tolist(), "high": high.tolist()}
        scene = self._scene(control="ee_delta", workspace=box)
        scene.reset(home=False)
        lowest, limited = float("inf"), 0
        for _ in range(steps):
            _, info = scene.step(np.array([0.0, 0.0, -1.0, -1.0]))
            limited += "workspace" in info["limited"]
            lowest = min(lowest, float(scene.tcp()[2]))
        self.arm.wait()
        r = settle(self.arm.read)
        lowest = min(lowest, float(r.ee_pos[2]))
        scene.stop_motion()
        self.arm.move_joints(self.home, wait=True)
        ok = limited > 0 and lowest >= low[2] - 0.01
        return ok, (
            f"floor at z={low[2]:.3f} m: lowest hand z {lowest:.3f} m, {limited}/{steps} steps "
            "limited by the box"
        )

    def check_safety_stop(self) -> tuple[bool, str]:
        """The agent's safety monitor with a box 4 cm ahead of the hand; the policy keeps pushing;
        the monitor's stop must stop the arm short of the box's wall."""
        from colada.agents.safety import SafetyLimits, SafetyMonitor

        scene = self._scene()
        scene.reset(home=False)
        params = scene.safety_parameters()
        start = scene.tcp()
        wall = float(start[0] + 0.04)
        hi = list(params["workspace_hi"])  # type: ignore[arg-type]
        hi[0] = wall
        limits = SafetyLimits(**{**params, "workspace_hi": tuple(hi), "max_jerk": 100.0})  # type: ignore[arg-type]
        monitor = SafetyMonitor.watching(scene, limits)
        q = scene._reading.q.copy()  # type: ignore[union-attr]
        reason, steps = None, 0
        for k in range(1, 60):  # shoulder forward: the hand moves along +x
            steps = k
            q = q + np.array([0.0, 0.015, 0.0, 0.015, 0.0, 0.0, 0.0])
            try:
                scene.step(monitor.check_action(np.concatenate([q, [-1.0]])))
                monitor.check_state()
            except SafetyViolation as stop:
                reason = str(stop)
                break
        t0 = time.monotonic()
        r = settle(self.arm.read, 5.0)
        rest = time.monotonic() - t0
        ok = reason is not None and rest < 4.9 and r.ee_pos[0] <= wall + 0.01
        self.arm.move_joints(self.home, wait=True)
        return ok, (
            f"stopped at step {steps}: {reason or 'no stop'}; at rest after {rest:.2f} s with the "
            f"hand at x={r.ee_pos[0]:.3f} m (wall {wall:.3f})"
        )

    def check_reconnect(self) -> tuple[bool, str]:
        before = settle(self.arm.read).q
        scene = self._scene()
        scene.reconnect()
        after = self.arm.read().q
        drift = float(np.abs(after - before).max())
        return (
            drift < 1e-3,
            f"connection closed and made again; joints moved {drift:.1e} rad meanwhile",
        )

    def check_shutdown(self) -> tuple[bool, str]:
        self._scene().close()
        probe = FrankyArm(self.host, realtime=self.arm.realtime)
        probe.connect()  # the robot takes one client: this fails unless the session was released
        probe.read()
        probe.close()
        return (
            not self.arm.connected,
            "motion stopped, connection released (a new client connected)",
        )


def run_robot_check(lab: LabConfig, host: str | None = None, stream_steps: int = 30) -> CheckReport:
    """The bring-up checks (see `RobotCheck`); raises `HardwareError` when nothing answers."""
    return RobotCheck(lab, host, stream_steps).run()
