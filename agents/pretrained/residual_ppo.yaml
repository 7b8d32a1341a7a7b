seed: 5
total_timesteps: 2000000
n_envs: 64
base: scripted
policy_gain: 0.2
env:
  action_mode: residual
  push_impulse:
  - 6.0
  - 14.0
  push_interval:
  - 2.0
  - 4.0
ppo:
  learning_rate: 0.0001
  n_steps: 128
  batch_size: 4096
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch:
    - 128
    - 128
    log_std_init: -1.0
vecnormalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
eval:
  freq: 100000
  episodes: 8
checkpoint_freq: 500000
