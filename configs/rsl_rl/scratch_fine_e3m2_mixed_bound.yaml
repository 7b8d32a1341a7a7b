# Stage 2 of configs/rsl_rl/scratch_fine_e3m2.yaml on the mixed batch of scratch_fine_e3m2_mixed.yaml (16 of 128
# robots on MuJoCo, 71 minutes of the 2-hour budget, the same rewards) plus the action_bound term (weight 0.1):
# -mean_j max(|a_j| - 1, 0)^2 of the actions before the env clips them to ±1. The 0.5 ms from-scratch policies hold
# 67-73 % of their action components beyond the bound (both hip yaws and the waist yaw among them: a 0.5 rad twist
# of the pelvis against the feet, and the velocity error of 0.054 m/s that comes with it), where no reward term's
# gradient reaches the Gaussian's mean; a heading term could not undo it (scratch_fine_e3m2_mixed_heading.yaml).
# This asks whether pulling the means back inside the bound does (docs/sim2sim.md).
#   mkdir -p runs/rsl_scratch_fine_e3m2_mixed_bound && cp runs/rsl_scratch_fine_e3m2/curve.csv runs/rsl_scratch_fine_e3m2_mixed_bound/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_mixed_bound.yaml --resume runs/rsl_scratch_fine_e3m2/final_model.pt
# Started 2026-12-21 and stopped at that session's end, about 55 minutes into the stage (the last checkpoint seen,
# model_6300, at 40.8); its checkpoints, and stage 1's, went with that machine's runs/, so it has no result. Superseded by scratch_fine_e3m2_bound.yaml and
# scratch_fine_e3m2_bound_mixed.yaml: the term at weight 1.0 from the first iteration of stage 1.
seed: 0
n_envs: 128                    # as scratch_fine_e3m2.yaml's stage 1 (scratch_fine_smooth: 64)
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
mujoco_envs: 16                # the last 16 of the 128 robots on MuJoCo (at the same 0.5 ms), 112 on ours
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init: [0.0, 6.0]
  sim_config:                  # as scratch_fine.yaml (configs/sim.yaml fields that change)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
  reward_weights: {velocity_mean: 2.0, yaw_rate_mean: 1.0, action_rate: 0.5, joint_limits: 2.0, foot_slip: 0.3,
                   torque: 0.5, action_bound: 0.1}
  reward_scales: {velocity_mean: 0.1, yaw_rate_mean: 0.2}
runner:
  num_steps_per_env: 32
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 3         # scratch_fine_smooth: 5 epochs x 4 minibatches
    num_mini_batches: 2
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
