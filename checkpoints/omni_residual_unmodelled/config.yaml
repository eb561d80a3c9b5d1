experiment: omni_residual_unmodelled
seed: 0
env:
  name: omni
  I_w: 0.02108
  I_v: 11.25
  r: 0.0245
  c: 5.983e-06
  m: 9.4
  L: 0.178
  dt: 0.01
  duration: 10.0
  u_max: 5.0
  membership: triangular
  centres:
  - -1.0
  - 0.0
  - 1.0
  gaussian_sigma: 0.5
  lmi_solver: CLARABEL
  lmi_mu: 5.0
  lmi_phi0: 1.0
  lmi_eps: 1.0e-06
  alpha_hi: 20.0
  alpha_tol: 0.001
  design_alpha: null
  smc_K:
  - 2.0
  - 2.0
  - 2.0
  smc_eta: 1.0
  smc_boundary: 0.1
  regulation_x0:
  - 0.2
  - 0.2
  - 0.1
  regulation_ref:
  - 0.5
  - 0.5
  - 0.5
  track_radius: 1.0
  track_period: 10.0
  track_phi_rate: 0.5
  dist_step_max: 1.0
  dist_sin_max: 1.0
  dist_freq:
  - 0.1
  - 1.0
  dist_coulomb_max: 0.3
  mismatch_m: 0.3
  mismatch_I_v: 0.3
  mismatch_c:
  - 0.1
  - 10.0
  mismatch_r: 0.05
  family: unmodelled
  unmodelled_delay:
  - 0.01
  - 0.03
  unmodelled_slip:
  - 0.0
  - 0.3
  unmodelled_payload:
  - 0.0
  - 0.4
  unmodelled_com:
  - 0.0
  - 0.08
  unmodelled_viscous:
  - 0.0
  - 1.0
  unmodelled_coulomb:
  - 0.0
  - 0.4
  base: smc
  residual_scale: 1.0
  residual_mode: absolute
  residual_rate: 0.1
  residual_hold: foh
  decimation: 5
  dhat_lead: 0.6
  dhat_gains:
  - 0.3
  - 0.2
  residual_prior: 0.2
  residual_soften: 0.7
  residual_soft_boundary: 0.2
  residual_kp: 0.7
  obs_disturbance: tracked
  residual_filter: 0.1
  reward_error: 100.0
  reward_effort: 30.0
  reward_smooth: 0.1
  reward_tv: 1.5
  reward_relative: 0.0
  train_scenarios:
  - regulation
  - circle
  - figure8
agent:
  name: sac_residual
  total_timesteps: 160000
  num_envs: 32
  lr: 0.0003
  buffer_size: 300000
  learning_starts: 10000
  batch_size: 256
  gamma: 0.98
  tau: 0.01
  train_freq: 1
  gradient_steps: 4
  ent_coef: auto
  target_entropy: -3.0
  net_arch:
  - 128
  - 128
  train_rl_only: false
  time_limit_min: 45.0
  save_every: 40000
  ensemble_reward_relative:
  - 0.0
  - 0.4
  ensemble_timesteps:
  - 160000
  - 480000
