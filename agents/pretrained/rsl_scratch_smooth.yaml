# The run config of rsl_scratch_smooth.pt: rsl_scratch.pt (configs/rsl_rl/scratch.yaml, 49 min) resumed with
# configs/rsl_rl/scratch_smooth.yaml (stride-mean velocity rewards and the action-rate, joint-limit, foot-slip
# and 5x torque regularisers). The checkpoint is model_21000.pt of that run: 103.9 min of training in all
# (within the 2-hour budget), 43.0M env steps; it was chosen among the run's checkpoints 15000, 16000, ...,
# 24000 and the final one (24,217 iterations, 120.0 min) by falls, then velocity error, on tuning seeds
# 500-699 (docs/baselines.md). docs/curves/rsl_scratch_smooth.csv is the whole curve.
seed: 0
n_envs: 64
max_iterations: 50000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 71
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init:
  - 0.0
  - 6.0
  reward_weights:
    velocity_mean: 2.0
    yaw_rate_mean: 1.0
    action_rate: 0.5
    joint_limits: 2.0
    foot_slip: 0.3
    torque: 0.5
  reward_scales:
    velocity_mean: 0.1
    yaw_rate_mean: 0.2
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
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.005
    learning_rate: 0.001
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
      init_std: 0.3
  critic:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
