# A from-scratch run on converged contact (issue 13 item 1, issue 15), stage 1 of 2: configs/rsl_rl/scratch.yaml
# (absolute joint targets, no feed-forward, no scripted controller) on ours with a 0.5 ms step and a stiff
# tangential anchor spring (K_t 3e6 N/m, D_t 500 N s/m per point; configs/sim.yaml: 1 ms, 1e5, 100). Measured
# from 200 states of rsl_scratch_smooth.pt (docs/sim2sim.md, "The time step and the tangential spring"): one
# control step on ours and on MuJoCo from the same state and targets differs in the joint rates by a median of
# 1.5 and a p90 of 7.0 rad/s at the shipped settings, where each simulator alone is off its own 0.1 ms answer by
# 0.6 / 5.0 (ours) and 0.85 / 5.9 (MuJoCo): at 1 ms neither resolves these gaits. At 0.5 ms the rest is our
# tangential spring (0.49 / 2.4), and with K_t 3e6 the two agree to 0.28 / 0.94. The policy's sim_config is part
# of its env (agents.policies.POLICY_ENV): rh1 eval plays it at these settings on both simulators.
# Then scratch_fine_smooth.yaml for the remaining 71 minutes, resumed from this stage's checkpoint:
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine.yaml
#   mkdir -p runs/rsl_scratch_fine_smooth && cp runs/rsl_scratch_fine/curve.csv runs/rsl_scratch_fine_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_smooth.yaml --resume runs/rsl_scratch_fine/final_model.pt
# Stage 1 as run (2026-12-21, alone on the cores): 49.0 min, 11.6M steps at 3,959 steps/s; 0.33 of the ended training
# episodes fell over its last 200 iterations (rsl_scratch.pt: 0.16). After stage 2 (scratch_fine_smooth.yaml), held out
# (seeds 11000-11199): 11.5 % falls on ours, 15.5 % on MuJoCo at 0.5 ms, 0.069 / 0.070 m/s: it transfers, but misses
# issue 13's goal (<= 5 %, <= 0.05 m/s); not shipped (docs/sim2sim.md). Curve: docs/curves/rsl_scratch_fine_smooth.csv.
seed: 0
n_envs: 64                     # robots in the native batched env
max_iterations: 50000
max_minutes: 49                # stage 1 of the 2-hour budget, as scratch.yaml's rsl_scratch.pt
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
mujoco_envs: 0                 # the last this many of n_envs simulated by MuJoCo: a mixed batch (docs/sim2sim.md)
env:                           # Rh1Walk-v1 keyword arguments (configs/env.yaml fields)
  action_mode: pose
  residual_scale: 0.5          # rad at a = ±1 about the standing pose
  feedforward: false
  reference_init: [0.0, 6.0]   # s into the reference walk at reset (reference state initialisation)
  sim_config:                  # configs/sim.yaml fields that change (over the defaults)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
runner:                        # rsl_rl OnPolicyRunner train_cfg, passed as it is
  num_steps_per_env: 32
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.005
    learning_rate: 1.0e-3
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
  actor:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
    distribution_cfg: {class_name: GaussianDistribution, init_std: 0.3}
  critic:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
