# The residual of configs/rsl_rl/residual.yaml (PD targets = reference joints + 0.1 rad · a, with the
# reference's feed-forward, no scripted stabiliser) trained with the reward that made the from-scratch
# policy walk (configs/rsl_rl/scratch_smooth.yaml: stride-mean velocity and yaw rate, action rate, joint
# stops, sliding soles, 5x torque), scratch.yaml's PPO settings (learning rate 1e-3, entropy 0.005),
# and no pushes in training (rsl_scratch_smooth, trained without them, falls in none of the pushed
# episodes). 30 min budget.
seed: 0
n_envs: 64
max_iterations: 20000
max_minutes: 30                # the budget: stop after 30 min of training, keep the model
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
env:
  action_mode: residual
  residual_scale: 0.1
  feedforward: true
  reference_init: [0.0, 6.0]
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
