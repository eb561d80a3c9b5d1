# @package _global_
# 2-D occupancy-grid mapping from RGB-D in the MuJoCo house (Alban, Chen, Lin 2019): our visual SLAM with the
# height-band projection against Open3D's odometry, ground-truth poses and the 2-D LIDAR, on the tour of the
# held-out house eval.seed_base (or eval.seed). Analytic: no checkpoint. ogm_house at the camera's 640x480 mode
# (rendering the tour takes about four times as long).
defaults:
  - override /env: house
  - override /agent: null

experiment: ogm_house_vga
task: ogm
num_threads: 1
env:
  image_width: 640
  image_height: 480
  slam:
    ba_worker: false  # the local BA inline (a worker process gives the same results, slower: benchmarks/ogm_speed.py)
eval:
  checkpoint_kind: null
  episodes: 1
  seed_base: 1000000
  paper:
    ate_orbslam2_tum_fr1_desk_m: 0.016
  targets:
    - {name: ate_loop_closure, metric: ate_rmse_m.slam, op: "<=", value: 0.03}
    - {name: drift_without_loop_closure, metric: rpe_drift_pct.slam_no_loop, op: "<=", value: 1.0}
    - {name: ate_half_of_open3d, metric: ate_ratio.slam_vs_open3d, op: "<=", value: 0.5}
    - {name: map_f1, metric: map_f1.slam, op: ">=", value: 0.90}
    - {name: obstacle_recall_height_band, metric: obstacle_recall.slam, op: ">=", value: 0.95}
    - {name: free_false_occupied, metric: free_false_occupied.slam, op: "<=", value: 0.02}
