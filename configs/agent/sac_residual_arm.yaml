# SB3 SAC residual on the RA605 impedance controller (fields: irobotics/agents/residual/config.py), sized for
# about 25 minutes on 2 shared CPU cores with one torch thread: 64 batched arms, one gradient step per vector step
defaults:
  - sac_residual_schema
  - _self_

total_timesteps: 3_000_000  # transitions over all arms; the wall-clock cap (time_limit_min) usually ends it first
num_envs: 64
lr: 3.0e-4
buffer_size: 500_000
learning_starts: 20_000
batch_size: 256
gamma: 0.98
tau: 0.01
train_freq: 1
gradient_steps: 1
ent_coef: auto_0.01
target_entropy: -3.0
net_arch: [128, 128]
train_rl_only: false
time_limit_min: 22.0
save_every: 256_000
