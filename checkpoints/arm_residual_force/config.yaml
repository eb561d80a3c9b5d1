experiment: arm_residual_force
seed: 0
env:
  dt: 0.001
  decimation: 10
  wn: 60.0
  zeta: 1.0
  ki_ratio: 0.1
  prefilter: true
  gravity_ff: true
  m_d: 100.0
  b_d: 100.0
  k_d: 100.0
  compliance: 0.0
  K_p: 0.75
  K_i: 0.01
  action_scale: 0.002
  base: analytic_best
  fl_kp: 0.45
  fl_ki: 320.0
  fl_kd: 0.0
  fl_adapt: false
  fl_forget: 2.0
  fl_tare: true
  fl_deriv_tau: 0.02
  fl_tangential: 1.0
  tare_time: 0.4
  fl_plane: false
  fl_plane_forget: 10.0
  fl_plane_window: 20
  fl_goal_hold: true
  fl_integrate_press: false
  fl_deficit_ff: true
  mismatch: false
  mm_stiffness:
  - 1000.0
  - 20000.0
  mm_damping:
  - 0.25
  - 2.0
  mm_tilt_deg: 3.0
  mm_offset_mm: 3.0
  mm_friction:
  - 0.0
  - 0.3
  mm_payload_kg:
  - 0.0
  - 0.3
  mm_ft_bias_N: 1.0
  mm_ft_noise_N:
  - 0.0
  - 0.3
  mm_joint_friction:
  - 0.5
  - 2.0
  observe_controller: true
  residual_on: force_ref
  residual_force_N: 3.0
  residual_force_xy_N: 0.0
  residual_tau: 0.2
  reward_mode: tracking
  reward_force_N: 1.0
  reward_effort: 0.01
  reward_press_weight: 0.05
  reward_relative: false
  residual_gate_K:
  - 2000.0
  - 3000.0
  residual_gate_open_s: 0.25
  residual_gate_hold: true
  residual_gate_window: 10
  residual_shield_N:
  - 0.1
  - 0.3
  name: arm_force
  target_force: 19.61
  cell_position:
  - 0.45
  - 0.0
  - 0.25
  cell_stiffness: 5000.0
  cell_damping: 200.0
  start_height: 0.005
  hold_before: 0.5
  press_time: 6.0
  hold_after: 4.0
  steady_window: 2.0
agent:
  name: sac_residual
  total_timesteps: 3000000
  num_envs: 32
  lr: 0.0003
  buffer_size: 500000
  learning_starts: 20000
  batch_size: 256
  gamma: 0.99
  tau: 0.01
  train_freq: 1
  gradient_steps: 8
  ent_coef: auto_0.01
  target_entropy: -6.0
  net_arch:
  - 128
  - 128
  train_rl_only: false
  time_limit_min: 25.0
  save_every: 256000
  ensemble_reward_relative: []
  ensemble_timesteps: []
obs_dim: 33
