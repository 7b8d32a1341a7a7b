# The run config of rsl_residual_e3m2.pt: rh1 train --trainer rsl_rl --config configs/rsl_rl/residual_b4096_e3m2.yaml
# (seed 0, 30 min on a 2-core CPU, 11,473 steps/s). The checkpoint is model_4000.pt of that run, at 25.0 min and
# 16.4M env steps, chosen on tuning seeds 500-699 among the checkpoints at every 5 min (docs/baselines.md).
seed: 0
n_envs: 128
max_iterations: 20000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 30
env:
  action_mode: residual
  residual_scale: 0.1
  feedforward: true
  reference_init:
  - 0.0
  - 6.0
  push_impulse:
  - 6.0
  - 14.0
  push_interval:
  - 2.0
  - 6.0
runner:
  num_steps_per_env: 32
  save_interval: 100
  obs_groups:
    actor:
    - policy
    critic:
    - critic
  algorithm:
    class_name: PPO
    num_learning_epochs: 3
    num_mini_batches: 2
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.0
    learning_rate: 0.0005
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
  actor:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
    distribution_cfg:
      class_name: GaussianDistribution
      init_std: 0.2
  critic:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
