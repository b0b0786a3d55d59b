# The seed's setup (paper appendix A.1): a Franka FR3, three RealSense D435 cameras (front view,
# top-down view, wrist) and a 3Dconnexion SpaceMouse. Serial numbers and the IP are
# placeholders: replace them with your own (`rs-enumerate-devices -s` lists the serials).
# Frame: the FR3's base frame (x forward from the base, z up); the table top is z = 0.
name: fr3-three-d435

robot:
  ip: 172.16.0.2
  control: joint_position      # 7 joint targets + gripper, as the seed's robot and the FR3 kitchen; or ee_delta
  policy_hz: 10                # control and camera-sampling rate of the policy loop
  action_scale_m: 0.01         # metres per action unit, as in simulation
  workspace:                   # fingertip centre, base frame (m)
    low: [0.25, -0.35, 0.01]
    high: [0.70, 0.35, 0.55]
  max_speed_m_s: 0.15          # end-effector speed cap; 0.015 m per step at 10 Hz
  max_joint_step_rad: 0.05     # joint_position mode: largest change per step
  leash_m: 0.03                # the commanded target never leads the hand by more than this
  relative_dynamics_factor: 0.1  # franky scales the FR3's velocity/acceleration/jerk limits by this
  home_joints: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  collision:                   # the FR3's own reflex thresholds (set_collision_behavior)
    torque_nm: 20.0
    force_n: 30.0
  danger_torque_nm: 12.0       # external joint torque estimate that danger() reports
  gripper:
    max_width_m: 0.08
    speed_m_s: 0.05
    force_n: 20.0
  state_joints: false          # true appends the 7 joint angles to the state vector
  realtime: true               # franky refuses to run without a real-time kernel (PREEMPT_RT)
  external_torque_estimate: true  # danger() watches tau_ext_hat_filtered

cameras:
  width: 640
  height: 480
  fps: 30
  image_size: 128              # square pictures for the policy (centre crop, then resize)
  crop: center
  max_skew_ms: 40              # the three frames of one observation lie within this
  max_age_ms: 150              # a frame older than this at sampling time is an error
  devices:
    - {role: front, serial: "000000000001", rotate: 0}
    - {role: top, serial: "000000000002", rotate: 180}
    - {role: wrist, serial: "000000000003", rotate: 0}

spacemouse:
  device: null                 # first SpaceMouse found
  axes: ["+y", "-x", "+z"]     # operator behind the robot: push away = +x, push right = -y
  rot_axes: ["+pitch", "-roll", "+yaw"]  # tilt and twist the cap the same way (null: no rotation)
  deadband: 0.1
  scale: 1.0
  deadman_button: 0            # hold the left button to move
  gripper_button: 1            # right button toggles the gripper (released deadman: done)
