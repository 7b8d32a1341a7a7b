# Stage 2 of configs/rsl_rl/scratch_fine_e3m2.yaml (converged contact, 128 robots x 32 steps, 3 epochs x 2
# minibatches): scratch_fine_smooth.yaml's rewards for the remaining 71 minutes of the 2-hour budget, with stage 1's
# update settings.
#   mkdir -p runs/rsl_scratch_fine_e3m2_smooth && cp runs/rsl_scratch_fine_e3m2/curve.csv runs/rsl_scratch_fine_e3m2_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_smooth.yaml --resume runs/rsl_scratch_fine_e3m2/final_model.pt
# Run in two sittings (--minutes 24, then --resume runs/rsl_scratch_fine_e3m2_smooth/final_model.pt --minutes 47): 71.0
# minutes, 25.7M steps at 6,015 and 6,044 steps/s (44.2M in the 2 hours); 0.020 of the ended training episodes fell over
# the last 200 iterations. Its final checkpoint is runs/retired/rsl_scratch_fine_e3m2.pt: held out (seeds
# 11000-11199, commands) 1.0 % falls on ours at 0.0505 m/s, 5.5 % on MuJoCo at 0.057 m/s (docs/sim2sim.md).
seed: 0
n_envs: 128                    # as scratch_fine_e3m2.yaml's stage 1 (scratch_fine_smooth: 64)
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init: [0.0, 6.0]
  sim_config:                  # as scratch_fine.yaml (configs/sim.yaml fields that change)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
  reward_weights: {velocity_mean: 2.0, yaw_rate_mean: 1.0, action_rate: 0.5, joint_limits: 2.0, foot_slip: 0.3,
                   torque: 0.5}
  reward_scales: {velocity_mean: 0.1, yaw_rate_mean: 0.2}
runner:
  num_steps_per_env: 32
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 3         # scratch_fine_smooth: 5 epochs x 4 minibatches
    num_mini_batches: 2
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
