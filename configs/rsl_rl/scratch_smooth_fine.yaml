# Stage 2 of a from-scratch run on converged contact, after the fast stage 1: configs/rsl_rl/scratch.yaml's
# 49-minute checkpoint (rsl_scratch.pt, trained at the shipped 1 ms) resumed for the remaining 71 minutes of the
# 2-hour budget with scratch_smooth.yaml's rewards and update settings (the stage 2 of rsl_scratch_smooth.pt) on
# scratch_fine.yaml's contact (0.5 ms step, tangential spring K_t 3e6 N/m, D_t 500 N s/m), where one control step
# of ours is converged and near MuJoCo's (python benchmarks/sim2sim_transfer.py --convergence). scratch_fine ran
# both stages at 0.5 ms (31.6M samples in 2 h against rsl_scratch_smooth's 49.6M); here stage 1 keeps the 1 ms speed.
#   mkdir -p runs/rsl_scratch_smooth_fine && cp docs/curves/rsl_scratch.csv runs/rsl_scratch_smooth_fine/curve.csv
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_smooth_fine.yaml --resume runs/retired/rsl_scratch.pt
# As run (2026-12-21, alone on the cores): 71.0 min, 14.9M steps at 3,508 steps/s (120.0 min, 37.5M in all); 0.14 of
# the ended training episodes fell over its last 200 iterations, but on tuning seeds 500-599 the final checkpoint fell
# in 59 / 84 % (ours / MuJoCo), model_16200 in 58 / 80 %, model_17200 in 23 / 55 % (scratch_fine: 8 / 15 %). Worse than
# scratch_fine on both simulators; no held-out run, not shipped (docs/sim2sim.md).
seed: 0
n_envs: 64
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init: [0.0, 6.0]
  sim_config:                  # as scratch_fine.yaml (configs/sim.yaml fields that change)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
  reward_weights: {velocity_mean: 2.0, yaw_rate_mean: 1.0, action_rate: 0.5, joint_limits: 2.0, foot_slip: 0.3,
                   torque: 0.5}
  reward_scales: {velocity_mean: 0.1, yaw_rate_mean: 0.2}
runner:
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
