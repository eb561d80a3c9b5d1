# @package _global_
# RA605 force regulation on a load cell (Section VIII-A) under contact the controller does not know (irobotics/envs/arm/mismatch.py): the
# paper's PI kinematic impedance controller, analytic_best (tare + stiffness RLS for the goal depth + PID force loop on the set-point,
# gains from studies/arm_analytic_grid.py on dev seeds) and an SB3 SAC residual on the impedance force reference on top
# of analytic_best.
defaults:
  - override /env: arm_force
  - override /agent: sac_residual_arm

experiment: arm_residual_force
task: arm
num_threads: 1
env:
  base: analytic_best
  observe_controller: true
  reward_mode: tracking
  reward_effort: 0.01
  reward_press_weight: 0.05  # the press's force errors (contact onset under unknown offset and stiffness) would drown the window's
  # the residual adds up to 3 N along the normal to the force the impedance filter sees (at steady state the contact
  # force moves by 0.91-0.995 of it over 1-20 kN/m), low-passed over 0.2 s; no in-plane authority
  residual_on: force_ref
  residual_force_N: 3.0
  residual_force_xy_N: 0.0
  residual_tau: 0.2
  # safety gate from the RLS stiffness estimate the policy observes: full authority up to 2 kN/m, none from 3 kN/m on
  # (linear in log K between; chosen on dev seeds 500,016-500,047): the residual's gain is the soft contacts' offset,
  # and on stiffer ones it pressed too hard
  residual_gate_K: [2000.0, 3000.0]
  # the gate closes at once and opens over 0.25 s across that width (chosen on dev seeds 500,100-500,195): the first
  # estimates of a stiff contact, a few tenths of a second below 3 kN/m, leave it shut
  residual_gate_open_s: 0.25
  # and it keeps its press-end reading through the hold, where the RLS estimate drifts (the probe barely moves)
  residual_gate_hold: true
  # and it reads its own RLS estimate, updated on 10-tick means of the tared force and the probe height: the per-tick
  # F/T reading rings with the stiff probe-platen contact, which biases the loop's estimate low by payload, friction and
  # tilt (studies/arm_rls_bias.py); added to the published residual without retraining (its training gate read the
  # per-tick estimate), chosen on dev seeds 500,016-500,047 and 500,100-500,195 (studies/arm_gate_probe.py --windows)
  residual_gate_window: 10
  # sign shield from the observed force error e (low-passed over 0.1 s): a residual pushing the force away from the
  # reference keeps full authority while |e| <= 0.1 N and none from 0.3 N on (chosen on dev seeds 500,100-500,195);
  # on soft contacts whose RLS estimates are off the unshielded policy pulled away from a deficit
  residual_shield_N: [0.1, 0.3]
  # analytic_best: stiffness adaptation and k_d from 60 candidates on dev seeds 500,000-500,007
  # (studies/arm_analytic_grid.py --scenario force; results/arm_analytic_grid_force.json: 0.703 N); k_p, k_i from 15
  # candidates with the held goal depth, the integrator from the press end and the deficit feed-forward below, on dev
  # seeds 500,000-500,015 and 500,100-500,115 (--dev 16 [--dev-seed 500100] --goal-hold --after-press --deficit-ff;
  # results/arm_analytic_grid_force_goal_after_press_deficit_ff*.json): the lowest mean over both, ties within 1 % to the
  # smaller worst condition: 0.068 / 0.069 N
  fl_kp: 0.45
  fl_ki: 320.0
  fl_kd: 0.0
  fl_adapt: false
  # the press's goal depth from the RLS estimates of K_e and x_e, held from the end of the press (through the hold they
  # drift: the probe barely moves); without it the soft contacts keep a steady offset (studies/arm_error_budget.py)
  fl_goal_hold: true
  # the force loop integrates from the end of the press on (conditional integration): integrated through the press,
  # the nominal force profile's transient winds the integrator up by tens of N s, and it unwinds only slowly through
  # the compliant impedance, a steady offset of about -0.2 N even on the nominal contact (studies/arm_error_budget.py)
  fl_integrate_press: false
  # and the steady-state force deficit of the nominal press under the RLS estimates fed forward on the impedance's force
  # input, through the gate and shield above, which it makes part of analytic_best (on dev seeds 500,000-500,015:
  # 0.122 -> 0.086 N at k_p 0.6, k_i 160; the gains above then searched again with it)
  fl_deficit_ff: true
agent:
  gamma: 0.99  # 1 s horizon: the impedance answers a force-reference change within about a second
  gradient_steps: 8  # the sim is the cost: 8 updates per 32-arm step
  target_entropy: -6.0  # exploration noise of a few hundredths of the bound per axis once learning starts
  time_limit_min: 25.0
  num_envs: 32
eval:
  checkpoint_kind: arm_residual
  episodes: 16
  seed_base: 1000000
  targets:
    - {name: rmse_50pct_below_paper, metric: force_rmse_reduction_vs_paper.residual, op: ">=", value: 0.5}
    - {name: rmse_20pct_below_analytic_best, metric: force_rmse_reduction_vs_analytic_best.residual, op: ">=", value: 0.2}
    - {name: no_condition_5pct_worse, metric: worst_condition_ratio.residual, op: "<=", value: 1.05}
    - {name: peak_no_higher, metric: peak_force_N.residual, op: "<=", ref: peak_force_N.analytic_best}
