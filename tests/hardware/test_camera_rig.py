"""Camera synchronization on synthetic cameras driven by a manual clock."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import HardwareError
from colada.hardware import CameraRig, CamerasConfig, ManualClock, RateController, SyntheticCamera
from colada.hardware.config import CameraDevice


def _config(**kw) -> CamerasConfig:
    devices = [
        CameraDevice(role="front", serial="000001"),
        CameraDevice(role="top", serial="000002", rotate=180),
        CameraDevice(role="wrist", serial="000003"),
    ]
    return CamerasConfig(devices=devices, image_size=32, fps=30, **kw)


def _rig(clock: ManualClock, cfg: CamerasConfig | None = None, **per_role) -> CameraRig:
    cfg = cfg or _config()
    sources = {
        d.role: SyntheticCamera(d.serial, clock, **per_role.get(d.role, {})) for d in cfg.devices
    }
    return CameraRig(sources, cfg, clock=clock)


def test_frames_at_the_policy_rate_are_synchronized():
    clock = ManualClock(1000.0)
    rig = _rig(clock, wrist={"phase_s": 0.011}, top={"phase_s": 0.02})
    rig.start()
    rate = RateController(10.0, clock)
    reports = []
    for _ in range(20):
        rate.sleep()
        images, report = rig.grab()
        reports.append(report)
    assert set(images) == {"front_rgb", "top_rgb", "wrist_rgb"}
    assert all(img.shape == (32, 32, 3) and img.dtype == np.uint8 for img in images.values())
    assert max(r.skew_ms for r in reports) < 34.0  # within one frame period of 30 fps
    assert max(r.oldest_age_ms for r in reports) < 34.0
    # Newest frames: at 10 Hz sampling of 30 fps cameras, frame numbers advance by 3.
    nums = [r.frame_numbers["front"] for r in reports]
    assert np.all(np.diff(nums) == 3) and not any(r.repeated for r in reports)


def test_mounting_rotation_is_undone_per_camera():
    clock = ManualClock()
    rig = _rig(clock)
    rig.start()
    clock.advance(0.05)
    images, _ = rig.grab()
    # The synthetic pattern has a white block top-left; the top camera is configured rotate=180.
    assert images["front_rgb"][1, 1].min() == 255
    assert images["top_rgb"][-2, -2].min() == 255 and images["top_rgb"][1, 1].min() < 255


def test_bgr_cameras_are_converted():
    clock = ManualClock()
    rig = _rig(clock, front={"order": "bgr"})
    rig.start()
    clock.advance(0.2)
    images, report = rig.grab()
    # Red channel holds the frame number mod 256, whatever order the camera delivers in.
    assert images["front_rgb"][20, 1, 0] == report.frame_numbers["front"] % 256


def test_sampling_faster_than_the_cameras_reports_repeats():
    clock = ManualClock()
    rig = _rig(clock, front={"fps": 6.0})
    rig.start()
    clock.advance(0.01)
    rig.grab()
    clock.advance(0.05)
    _, report = rig.grab()
    assert report.repeated == ("front",)


def test_a_camera_stuck_behind_is_out_of_sync():
    clock = ManualClock()
    # The wrist camera's stamps read 80 ms behind: its newest frame never matches the others.
    rig = _rig(clock, wrist={"clock_offset_s": 0.08})
    rig.start()
    clock.advance(0.2)
    with pytest.raises(HardwareError, match=r"out of sync: frames \d+ ms apart .*max_skew_ms"):
        rig.grab()


def test_a_stalled_camera_is_stale():
    clock = ManualClock()
    rig = _rig(clock, top={"stall_after": 3})
    rig.start()
    clock.advance(0.1)
    rig.grab()
    clock.advance(0.5)
    with pytest.raises(HardwareError, match=r"camera 'top' \(000002\): newest frame is \d+ ms old"):
        rig.grab()


def test_a_silent_camera_and_misuse():
    clock = ManualClock()
    rig = _rig(clock, wrist={"stall_after": 0})
    with pytest.raises(HardwareError, match="before start"):
        rig.grab()
    rig.start()
    clock.advance(0.1)
    with pytest.raises(HardwareError, match=r"'wrist' .* has delivered no frame"):
        rig.grab()
    with pytest.raises(HardwareError, match="not in the configuration"):
        CameraRig({"side": SyntheticCamera("000009", clock)}, _config(), clock=clock)


def test_realsense_rig_from_config_fails_clearly_without_devices():
    from colada.hardware import RealSenseCamera

    pytest.importorskip("pyrealsense2")
    cam = RealSenseCamera("123456789012")
    with pytest.raises(HardwareError, match="RealSense 123456789012 is not connected"):
        cam.start()
    with pytest.raises(HardwareError, match="before start"):
        cam.poll()


def test_replayed_frames_arrive_on_time_then_go_stale(tmp_path):
    from colada.hardware import ReplayCamera, replay_rig, write_replay_frames

    imgs = np.zeros((5, 48, 64, 3), np.uint8)
    imgs[..., 0] = (np.arange(5) * 40)[:, None, None]  # red = 40 x frame number
    for role in ("front", "top", "wrist"):
        write_replay_frames(tmp_path / role, imgs, fps=20)
    clock = ManualClock(500.0)
    rig = replay_rig(tmp_path, _config(), clock)
    rig.start()
    images, report = rig.grab()
    assert report.frame_numbers == {"front": 0, "top": 0, "wrist": 0} and report.skew_ms == 0
    clock.advance(0.1)
    images, report = rig.grab()
    assert report.frame_numbers["front"] == 2 and images["front_rgb"][5, 5, 0] == 80
    assert report.timestamps_s["front"] == pytest.approx(500.1)  # stamped in the host's time
    clock.advance(0.5)  # the recording ended 0.3 s ago: a stale camera, not a frozen picture
    with pytest.raises(
        HardwareError, match=r"camera 'front' \(front\): newest frame is \d+ ms old"
    ):
        rig.grab()
    with pytest.raises(HardwareError, match=r"no timestamps\.csv"):
        ReplayCamera(tmp_path / "side", clock)
    (tmp_path / "front" / "timestamps.csv").write_text(
        "number,t_s,file\n0,0.1,a.png\n1,0.0,b.png\n"
    )
    with pytest.raises(HardwareError, match="backwards"):
        ReplayCamera(tmp_path / "front", clock)
