seed: 5
total_timesteps: 3000000
n_envs: 64
base: scripted
policy_gain: 0.1
shift_gain: 0.03
env:
  action_mode: residual
  push_impulse:
  - 6.0
  - 14.0
  push_interval:
  - 2.0
  - 6.0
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
    log_std_init: -2.3
vecnormalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
checkpoint_freq: 500000
eval:
  freq: 100000
  episodes: 64
  n_envs: 32
