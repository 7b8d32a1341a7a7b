# Stage 2 of the from-scratch run (a reward curriculum): resume configs/rsl_rl/scratch.yaml's checkpoint
# with a tighter velocity-tracking kernel. Stage 1 (scratch.yaml) learns to stay up and walk under the wide
# kernels (σ_velocity 0.25 m/s: an error of 0.07 m/s still earns 92 % of the term); stage 2 sharpens the
# tracking (σ_velocity 0.1 m/s: 0.07 m/s earns 61 %) and weighs it double. Everything else is scratch.yaml's.
#   cp docs/curves/rsl_scratch.csv runs/rsl_scratch_stage2/curve.csv   # the wall-clock adds up over stages
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_stage2.yaml --resume runs/retired/rsl_scratch.pt
# max_minutes is what is left of the 2-hour budget after stage 1's 49 minutes.
# Result (runs/retired/rsl_scratch_2h.pt, docs/baselines.md): fewer falls than stage 1 (2.5 % against
# 4.0 % on the held-out seeds) but no better velocity tracking (0.076 against 0.070 m/s).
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
  reward_weights: {velocity: 2.0}
  reward_scales: {velocity: 0.1, yaw_rate: 0.2}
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
