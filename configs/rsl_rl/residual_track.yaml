# PPO residual on the online reference, tracking-weighted (Rh1Walk-v1, rsl_rl): residual.yaml's action,
# feed-forward, pushes and PPO settings, with a reward that makes following the reference pay more than
# staying up. residual.yaml's policy learnt a gait of its own (COG 229 mm RMS from the reference's, 17.5 %
# held-out falls) because its tracking terms (σ 5 cm) paid almost nothing once the COG was 10 cm off while
# alive + velocity + yaw rate still paid 2.5 of about 5 per step. Here the COG and feet kernels are wider
# (σ 8 cm: 10 cm off still earns 21 %) and weigh 3 and 2, joints 1, the alive bonus 0.5 and progress 0
# (the velocity term already rewards the speed).
# Result (one run, seed 0, 30.0 min, 10.5M steps, the CPU shared with other work for part of it): worse.
# On tuning seeds 500-599 it falls in 39 % of commanded episodes (residual.yaml's policy: 17 %) and its COG
# runs 512 mm RMS from the reference's (227): wider kernels paid it for drifting further. Not shipped.
seed: 0
n_envs: 64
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
  reward_weights: {com: 3.0, feet: 2.0, joints: 1.0, alive: 0.5, progress: 0.0}
  reward_scales: {com: 0.08, feet: 0.08}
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
