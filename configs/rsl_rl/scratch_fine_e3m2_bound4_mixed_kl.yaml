# Stage 2 of configs/rsl_rl/scratch_fine_e3m2_bound.yaml as scratch_fine_e3m2_bound_mixed_kl.yaml, with four times
# its action_bound weight (4.0). That run's final checkpoint, held out, puts 23.5 % of its action components beyond
# +-1 (mostly the arms) and falls in 8.0 % / 6.0 % on ours / MuJoCo (docs/sim2sim.md); this asks whether a stronger
# bound in stage 2 keeps the actions inside the range the PD targets were tuned for, and falls less.
#   mkdir -p runs/rsl_scratch_fine_e3m2_bound4_mixed_kl && cp runs/rsl_scratch_fine_e3m2_bound/curve.csv runs/rsl_scratch_fine_e3m2_bound4_mixed_kl/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_bound4_mixed_kl.yaml --resume runs/rsl_scratch_fine_e3m2_bound/final_model.pt
# As run (2026-12-21 21:14-22:26 UTC, alone on the cores): 71.0 min, 17.6M steps at 4,135 steps/s, 120.0 min and
# 47.1M steps in all. Checkpoint 10300 (49.8 min into the stage), chosen on tuning seeds 500-699 among it, 10800 and
# final (fixed before looking; none fell in <= 5 % on both simulators, 10300 the fewest), held out (seeds
# 11000-11199): 6.0 % falls on ours and 9.5 % on MuJoCo at 0.0405 / 0.0396 m/s, 1,523 J/m. Not shipped
# (docs/sim2sim.md): it spends 1,523 J/m against _kl25's 2,683 but falls more.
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
                   torque: 0.5, action_bound: 4.0}  # _kl.yaml: 1.0 (the only change)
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
    desired_kl: 0.005              # as _kl.yaml (scratch_fine_e3m2_bound_mixed.yaml: 0.01)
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
