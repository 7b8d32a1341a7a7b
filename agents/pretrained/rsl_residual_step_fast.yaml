# The run config of rsl_residual_step_fast.pt: rh1 train --trainer rsl_rl --config configs/rsl_rl/residual_step_fast.yaml
# (seed 0, 30 min on a 2-core CPU, 6,487 steps/s: 10 min of DAgger from the push-tuned scripted controller asking
# for capture-point steps, then PPO, on the 0.4 s single-support reference). The checkpoint is model_2600.pt of that
# run, at 27.8 min and 10.7M env steps, chosen on tuning seeds 500-699 (flat floor, 8-12 N·s pushes) and 600-699
# (18 N·s) among the checkpoints at 25 min and after (docs/baselines.md).
seed: 0
n_envs: 128
max_iterations: 20000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 30
mujoco_envs: 0
teacher:
  minutes: 10
  iterations: null
  critic_warmup: 500
  learning_rate: 0.001
  num_learning_epochs: 5
  gradient_length: 2
  max_grad_norm: 1.0
  gains:
    k_com: 0.3
    k_zmp: 0.6
    leak: 3.0
  step_gain: 1.0
env:
  action_mode: residual
  residual_scale: 0.1
  feedforward: true
  reference_init:
  - 0.0
  - 6.0
  step_action: 0.15
  step_action_deadband: 0.3
  gait_timing:
    t_single: 0.4
    t_double: 0.15
    min_t_single: 0.4
  push_impulse:
  - 6.0
  - 18.0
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
      init_std: 0.05
  critic:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
