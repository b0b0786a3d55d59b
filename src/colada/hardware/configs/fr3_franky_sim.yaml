# The simulated FR3 of franky-sim on loopback (`python -m colada.hardware.simulator`, or
# franky-sim's own `franky-sim`): what `colada robot check --host 127.0.0.1` and the tests use.
# Same limits as the lab's file; differences: no real-time kernel needed, and no external torque
# estimate to watch (franky-sim reports the commanded torques in that field). No cameras.
name: fr3-franky-sim

robot:
  ip: 127.0.0.1
  control: joint_position
  policy_hz: 10
  action_scale_m: 0.01
  workspace:
    low: [0.25, -0.35, 0.01]
    high: [0.70, 0.35, 0.55]
  max_speed_m_s: 0.15
  max_joint_step_rad: 0.05
  leash_m: 0.03
  relative_dynamics_factor: 0.1
  home_joints: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  collision:
    torque_nm: 20.0
    force_n: 30.0
  danger_torque_nm: 12.0
  gripper:
    max_width_m: 0.08
    speed_m_s: 0.05
    force_n: 20.0
  state_joints: true
  realtime: false
  external_torque_estimate: false
