# Stage 2 of a from-scratch run on a half-MuJoCo batch, within issue 13's 2-hour budget (issue 15): the same as
# scratch_mixed.yaml (scratch_smooth.yaml's rewards and update settings, 71 minutes after scratch.yaml's 49-minute
# checkpoint rsl_scratch.pt) but with 32 of the 64 robots on MuJoCo (mujoco_envs: 32), where scratch_mixed.yaml has
# 16. rsl_scratch_mixed (a quarter) fell in 16.5 % on MuJoCo with 3.4M MuJoCo samples; the run that went on with
# half the batch on MuJoCo reached 1.5 % after 11.5M in 273 minutes (docs/sim2sim.md). Since then the MuJoCo
# backend is about 1.5x faster, so a half batch gives this stage more MuJoCo samples in the same 71 minutes.
#   mkdir -p runs/rsl_scratch_mixed_half && cp docs/curves/rsl_scratch.csv runs/rsl_scratch_mixed_half/curve.csv
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_mixed_half.yaml --resume runs/retired/rsl_scratch.pt
# Result (not shipped): 6.7M steps, 3.3M on MuJoCo (no more than scratch_mixed.yaml's: the MuJoCo robots set the pace);
# held out 2.0 % falls on ours, 49 % on MuJoCo, 0.057 m/s; worse than rsl_scratch_mixed on both (docs/sim2sim.md).
seed: 0
n_envs: 64
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
mujoco_envs: 32                # the last 32 robots on MuJoCo, 32 on ours
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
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
