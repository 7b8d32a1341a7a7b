# Stage 2 of 2 of the from-scratch run on a mixed batch from its first iteration (issue 13 item 1, issue 15):
# scratch_mix.yaml's 40-minute checkpoint resumed with scratch_smooth.yaml's rewards and update settings
# (velocity over the stride, action rate, joint stops, sliding soles, torque) for the remaining 80 minutes
# of the 2-hour budget, the batch unchanged (32 of 64 robots on MuJoCo). Not shipped: its final checkpoint falls in
# 9 / 200 held-out episodes on ours and 62 / 200 on MuJoCo (docs/sim2sim.md).
#   mkdir -p runs/rsl_scratch_mix_smooth && cp runs/rsl_scratch_mix/curve.csv runs/rsl_scratch_mix_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_mix_smooth.yaml --resume runs/rsl_scratch_mix/final_model.pt
seed: 0
n_envs: 64
max_iterations: 50000
max_minutes: 80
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
