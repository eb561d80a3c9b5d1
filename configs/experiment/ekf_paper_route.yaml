# @package _global_
# The paper's route A-H (Cai, Kao, Lin, Table II) driven by a simulated Pioneer-3DX with the paper's sensors:
# the twins of Tables III-IV and Figs. 5-8 for GPS alone, EKF with IMU, VO + IMU, GPS + IMU + VO and the ESKF.
defaults:
  - override /env: ekf_route
  - override /agent: null

experiment: ekf_paper_route
task: ekf
num_threads: 1
eval:
  checkpoint_kind: null
  episodes: 20
  seed_base: 1000000
  paper:
    table_iii: {gps_x: 4.833333333, gps_y: 77.27333333, gps_all: 79.68780111, ekf_x: 2.558333333, ekf_y: 1.973333333, ekf_all: 3.745540089}
    table_iv: {gps_start_end: 4.223079445, gps_x: 4.48, gps_y: 4.26875, ekf_start_end: 1.893911296, ekf_x: 3.805, ekf_y: 1.88625}
  targets:
    - {name: ekf_rms_le_0.5x_gps.scene1, metric: rms_ratio.scene1.paper_ekf_over_gps_only, op: "<=", value: 0.5}
    - {name: ekf_rms_le_0.5x_gps.scene2, metric: rms_ratio.scene2.paper_ekf_over_gps_only, op: "<=", value: 0.5}
    - {name: imu_only_drifts.scene1, metric: rms_ratio.scene1.imu_only_over_gps_only, op: ">", value: 1.0}
    - {name: imu_only_drifts.scene2, metric: rms_ratio.scene2.imu_only_over_gps_only, op: ">", value: 1.0}
    - {name: vo_imu_drifts.scene1, metric: rms_m.scene1.vo_imu, op: ">", ref: rms_m.scene1.paper_ekf}
    - {name: vo_imu_drifts.scene2, metric: rms_m.scene2.vo_imu, op: ">", ref: rms_m.scene2.paper_ekf}
