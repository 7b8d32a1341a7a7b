# PPO from scratch: absolute joint targets in the joint ranges (no reference to lean on but the
# observation and the feed-forward torques); much harder than the residual variant.
seed: 0
total_timesteps: 20000000
n_envs: 64
env:
  action_mode: absolute
ppo:
  learning_rate: 3.0e-4
  n_steps: 64
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [256, 256]
    log_std_init: -1.0
vecnormalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
eval:
  freq: 200000
  episodes: 6
checkpoint_freq: 1000000
