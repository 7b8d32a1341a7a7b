# The run config of rsl_scratch.pt: rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch.yaml
# (seed 0; 49 of its 120 budget minutes on a 2-core CPU: 11000 iterations, 22.5M env steps).
# The whole checkpoint (actor, critic, optimiser): --resume continues it; docs/curves/rsl_scratch.csv
# is its curve.csv (copy it into the run folder to carry the wall-clock count on).
seed: 0
n_envs: 64
max_iterations: 50000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 49
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init:
  - 0.0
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
