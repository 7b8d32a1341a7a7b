# Stage 2 of configs/rsl_rl/scratch_fine_e3m2_bound.yaml as scratch_fine_e3m2_bound_mixed_kl.yaml, with half its
# desired_kl again (0.0025). Halving it from 0.01 to 0.005 bettered the end of the stage (the final checkpoint's
# tuning falls 56 % -> 4.5 %; held out 8.0 % / 6.0 % on ours / MuJoCo, docs/sim2sim.md); this asks whether smaller
# updates still lower the falls, or only slow the stage down.
#   mkdir -p runs/rsl_scratch_fine_e3m2_bound_mixed_kl25 && cp runs/rsl_scratch_fine_e3m2_bound/curve.csv runs/rsl_scratch_fine_e3m2_bound_mixed_kl25/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_bound_mixed_kl25.yaml --resume runs/rsl_scratch_fine_e3m2_bound/final_model.pt
# Trained 2026-12-21 19:33-20:44 UTC, alone on the cores but for light checks in its first 12 min: 71.0 min, 13.5M
# steps at 3,157 steps/s, 120.0 min (7200.2 s) and 42.9M steps with stage 1. The final checkpoint, chosen on tuning
# seeds 500-699 among it and 9500 and 9900 (fixed before looking; only it fell in <= 5 % on both simulators), held out
# (seeds 11000-11199): 1.5 % falls on ours and 2.5 % on MuJoCo at 0.0437 / 0.0440 m/s. Shipped as
# agents/pretrained/rsl_scratch_fine_e3m2_bound_mixed_kl25.pt (docs/sim2sim.md).
seed: 0
n_envs: 128                    # as scratch_fine_e3m2.yaml's stage 1 (scratch_fine_smooth: 64)
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
mujoco_envs: 16                # the last 16 of the 128 robots on MuJoCo (at the same 0.5 ms), 112 on ours
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init: [0.0, 6.0]
  sim_config:                  # as scratch_fine.yaml (configs/sim.yaml fields that change)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
  reward_weights: {velocity_mean: 2.0, yaw_rate_mean: 1.0, action_rate: 0.5, joint_limits: 2.0, foot_slip: 0.3,
                   torque: 0.5, action_bound: 1.0}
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
    desired_kl: 0.0025             # scratch_fine_e3m2_bound_mixed.yaml: 0.01, _kl.yaml: 0.005 (the only change)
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
