# Update-settings comparison (issue 13, item 3), rollout length: configs/rsl_rl/residual_b4096_e3m2.yaml with
# 64 robots × 64 steps per update (there: 128 × 32; the same 4096 samples), everything else equal.
# Wall-clock time to the goal: benchmarks/time_to_goal.py (docs/baselines.md).
seed: 0
n_envs: 64                     # 64 robots × 64 steps = 4096 samples per update
max_iterations: 20000
max_minutes: 30                # the budget: stop after 30 min of training, keep the model
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
env:
  action_mode: residual
  residual_scale: 0.1            # rad at a = ±1: the scripted stabiliser's corrections are 0.01-0.05 rad
  feedforward: true
  reference_init: [0.0, 6.0]
  push_impulse: [6.0, 14.0]
  push_interval: [2.0, 6.0]
runner:
  num_steps_per_env: 64
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 3
    num_mini_batches: 2
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.0
    learning_rate: 5.0e-4
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
  actor:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
    distribution_cfg: {class_name: GaussianDistribution, init_std: 0.2}
  critic:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
