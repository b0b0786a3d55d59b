"""`FrankyArm`: the FR3 (or Panda) through franky-control; nothing else touches the SDK."""

from __future__ import annotations

from typing import Any

import numpy as np

from colada.errors import HardwareError
from colada.hardware.arm import ArmReading

# Grippers of lost connections. Destroying a franky `Gripper` whose command is in flight hangs
# (about 60 s when the connection died: libfranka waits out the reply; for good when it did not),
# so such a one is parked here instead, never destroyed mid-command.
_PARKED_GRIPPERS: list[Any] = []


def _franky():
    try:
        import franky
    except ModuleNotFoundError:
        raise HardwareError(
            "the Franka adapter needs franky-control (pip install 'colada[hardware]' or franky-control)"
        ) from None
    except ImportError as e:  # the wheel's libfranka does not load
        raise HardwareError(f"franky-control is installed but does not load ({e})") from None
    return franky


class FrankyArm:
    """An FR3 (or Panda) through franky. Every SDK call of the project is in this class.

    Every SDK failure (franky's `NetworkException`, `ControlException`, ... and the bare
    `RuntimeError`s it raises after a lost connection) becomes one `HardwareError` naming the
    robot and the call; after one, `connect()` again (the scene's `reconnect()`) starts afresh.
    `realtime=False` lets franky run without a real-time kernel (a simulator, a bench test);
    a real arm wants True.
    """

    def __init__(
        self,
        ip: str,
        gripper_speed: float = 0.05,
        gripper_force: float = 20.0,
        max_width: float = 0.08,
        *,
        realtime: bool = True,
    ) -> None:
        self.ip = ip
        self.gripper_speed, self.gripper_force, self.max_width = (
            gripper_speed,
            gripper_force,
            max_width,
        )
        self.realtime = realtime
        self._robot: Any = None
        self._gripper: Any = None
        self._lost = False  # a call failed: the connection may be gone
        self._grip_future: Any = None  # the gripper command in flight, if any

    def _call(self, what: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except HardwareError:
            raise
        except Exception as e:  # franky's exceptions derive from Exception, some are RuntimeError
            self._lost = True
            raise HardwareError(
                f"Franka at {self.ip}: {what} failed: {e.__class__.__name__}: {e}"
            ) from None

    def connect(self) -> None:
        franky = _franky()
        mode = franky.RealtimeConfig.Enforce if self.realtime else franky.RealtimeConfig.Ignore
        # franky raises its own NetworkException, IncompatibleVersionException, RealtimeException
        try:
            self._robot = franky.Robot(self.ip, realtime_config=mode)
            self._gripper = franky.Gripper(self.ip)
        except Exception as e:
            self._robot = self._gripper = None
            raise HardwareError(
                f"cannot reach the Franka at {self.ip}: {e.__class__.__name__}: {e}"
            ) from None

    @property
    def connected(self) -> bool:
        return self._robot is not None

    def _need(self) -> Any:
        if self._robot is None:
            raise HardwareError(f"Franka at {self.ip}: not connected (call connect() first)")
        return self._robot

    def configure(self, dynamics_factor: float, torques: list[float], forces: list[float]) -> None:
        robot = self._need()

        def apply() -> None:
            robot.relative_dynamics_factor = dynamics_factor
            robot.set_collision_behavior(torques, forces)

        self._call("configure", apply)

    def read(self) -> ArmReading:
        robot = self._need()
        s = self._call("reading the state", lambda: robot.state)
        has_errors = self._call("reading the error state", lambda: robot.has_errors)
        width = self._call("reading the gripper", lambda: self._gripper.width)
        pose = s.O_T_EE
        return ArmReading(
            ee_pos=np.asarray(pose.translation, dtype=np.float64).ravel(),
            ee_quat=np.asarray(pose.quaternion, dtype=np.float64).ravel(),
            q=np.asarray(s.q, dtype=np.float64).ravel(),
            dq=np.asarray(s.dq, dtype=np.float64).ravel(),
            tau_ext=np.asarray(s.tau_ext_hat_filtered, dtype=np.float64).ravel(),
            joint_contact=np.asarray(s.joint_contact, dtype=np.float64).ravel(),
            joint_collision=np.asarray(s.joint_collision, dtype=np.float64).ravel(),
            cartesian_collision=np.asarray(s.cartesian_collision, dtype=np.float64).ravel(),
            gripper_width=float(width),
            errors=str(s.current_errors) if has_errors else None,
            q_d=np.asarray(s.q_d, dtype=np.float64).ravel(),
        )

    def ee_motion(self, position: np.ndarray, quat_xyzw: np.ndarray) -> Any:
        """The franky motion to an absolute fingertip pose (built without a robot)."""
        franky = _franky()
        target = franky.Affine(
            translation=np.asarray(position, dtype=np.float64),
            quaternion=np.asarray(quat_xyzw, dtype=np.float64),
        )
        return franky.CartesianMotion(target, franky.ReferenceType.Absolute)

    def joint_motion(self, q: np.ndarray) -> Any:
        """The franky motion to absolute joint angles (built without a robot)."""
        return _franky().JointMotion(np.asarray(q, dtype=np.float64))

    def move_ee(self, position: np.ndarray, quat_xyzw: np.ndarray) -> None:
        # Asynchronous: the next step's target preempts this one, replanned by franky (Ruckig).
        robot = self._need()
        motion = self.ee_motion(position, quat_xyzw)
        self._call("a Cartesian motion", robot.move, motion, asynchronous=True)

    def move_joints(self, q: np.ndarray, wait: bool = False, timeout_s: float = 30.0) -> None:
        robot = self._need()
        self._call("a joint motion", robot.move, self.joint_motion(q), asynchronous=True)
        if wait and not self._call("waiting for a motion", robot.join_motion, timeout_s):
            raise HardwareError(
                f"Franka at {self.ip}: a joint motion did not end in {timeout_s:g} s"
            )

    def wait(self, timeout_s: float = 30.0) -> None:
        """Wait until the running motion has reached its target."""
        if not self._call("waiting for a motion", self._need().join_motion, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: a motion did not end in {timeout_s:g} s")

    def set_gripper(self, close: bool) -> None:
        if close:
            self.grasp(wait=False)
        else:
            self.move_gripper(self.max_width, wait=False)

    def _gripper_idle(self, timeout_s: float = 10.0) -> Any:
        """The gripper, once its previous command has ended. franky runs one gripper command at
        a time: a second one issued, or the Gripper destroyed, while one is in flight hangs."""
        if self._gripper is None:
            raise HardwareError(f"Franka at {self.ip}: not connected (call connect() first)")
        future, self._grip_future = self._grip_future, None
        if future is not None and not self._call("a gripper command", future.wait, timeout_s):
            raise HardwareError(
                f"Franka at {self.ip}: a gripper command did not end in {timeout_s:g} s"
            )
        return self._gripper

    def move_gripper(self, width: float, *, wait: bool = True, timeout_s: float = 10.0) -> bool:
        """Open or close the fingers to `width` (m); with `wait`, whether the move succeeded."""
        gripper = self._gripper_idle(timeout_s)
        future = self._call("a gripper move", gripper.move_async, float(width), self.gripper_speed)
        if not wait:
            self._grip_future = future
            return True
        return self._finish(future, "a gripper move", timeout_s)

    def grasp(self, width: float = 0.0, *, wait: bool = True, timeout_s: float = 10.0) -> bool:
        """Grasp with the configured force; with `width` 0 (the default) "anything": tolerances
        span the whole stroke. With `wait`, whether the hand holds something within them."""
        gripper = self._gripper_idle(timeout_s)
        future = self._call(
            "a grasp",
            gripper.grasp_async,
            float(width),
            self.gripper_speed,
            self.gripper_force,
            epsilon_inner=float(width),
            epsilon_outer=self.max_width,
        )
        if not wait:
            self._grip_future = future
            return True
        return self._finish(future, "a grasp", timeout_s)

    def _finish(self, future: Any, what: str, timeout_s: float) -> bool:
        if not self._call(what, future.wait, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: {what} did not end in {timeout_s:g} s")
        return bool(self._call(what, future.get))

    def recover(self) -> None:
        robot = self._need()
        if self._call("reading the error state", lambda: robot.has_errors):
            self._call("error recovery", robot.recover_from_errors)

    def stop(self) -> None:
        """Stop the running motion now (the arm brakes on its motion generator's limits)."""
        if self._robot is None:
            return
        robot = self._robot
        self._call("stopping", robot.stop)
        # The stopped motion ends in franky's "Move command preempted" ControlException, raised
        # by the next join/move; collect it here, where it is expected.
        try:
            robot.join_motion(1.0)
        except Exception as e:
            if "preempted" not in str(e).lower():
                raise HardwareError(
                    f"Franka at {self.ip}: stopping failed: {e.__class__.__name__}: {e}"
                ) from None

    def close(self) -> None:
        """Stop and drop the connection; a lost connection is not an error here."""
        try:
            self.stop()
        except HardwareError:
            pass
        if not self._lost and self._gripper is not None:
            try:
                self._gripper_idle()
            except HardwareError:
                pass
        if (self._lost or self._grip_future is not None) and self._gripper is not None:
            _PARKED_GRIPPERS.append(self._gripper)
        self._robot = self._gripper = self._grip_future = None  # franky closes its sockets
        self._lost = False
