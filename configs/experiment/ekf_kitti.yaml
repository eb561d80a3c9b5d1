# @package _global_
# GPS + IMU + VO fusion on the KITTI drive of the gtsam wheel (Cai, Kao, Lin, and beyond): GPS alone, the
# paper's EKF, the 15-state ESKF and the iSAM2 smoother against the OXTS positions. Nothing is learned.
defaults:
  - override /env: ekf_kitti
  - override /agent: null

experiment: ekf_kitti
task: ekf
num_threads: 1
eval:
  checkpoint_kind: null
  episodes: 8
  seed_base: 1000000
  targets:
    - {name: eskf_rms_le_0.4x_gps, metric: rms_ratio.eskf_over_gps_only, op: "<=", value: 0.4}
    - {name: eskf_rms_le_1.2x_isam2, metric: rms_ratio.eskf_over_isam2, op: "<=", value: 1.2}
    - {name: eskf_outage_error_le_10m, metric: max_outage_error_m.eskf, op: "<=", value: 10.0}
    - {name: eskf_nees_in_bounds_ge_0.9, metric: nees_in_bounds.eskf, op: ">=", value: 0.9}
