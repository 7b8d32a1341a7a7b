# Stage 2 of configs/rsl_rl/scratch_fine_e3m2_bound.yaml as scratch_fine_e3m2_bound_mixed_kl25.yaml (shipped as
# agents/pretrained/rsl_scratch_fine_e3m2_bound_mixed_kl25.pt), trained under the residual runs' pushes (6-14 N.s
# every 2-6 s). That policy falls in 7.5 % under 8-12 N.s pushes held out (the scripted controller 7.0 %) and in 25 %
# at 18 N.s; its stage 2 saw no pushes. This asks whether pushes in stage 2 lower those, with item 1's goal kept.
#   mkdir -p runs/rsl_scratch_fine_e3m2_bound_mixed_kl25_push && cp runs/rsl_scratch_fine_e3m2_bound/curve.csv runs/rsl_scratch_fine_e3m2_bound_mixed_kl25_push/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_bound_mixed_kl25_push.yaml --resume runs/rsl_scratch_fine_e3m2_bound/final_model.pt
# Result (2026-12-21/22, 71.0 min, 17.8M steps, in two sittings: resumed from model_9600.pt with --minutes 29.43;
# not shipped; docs/sim2sim.md): no checkpoint met <= 5 % on both simulators on the tuning seeds (final 26.5 / 28.0 %,
# 10200 4.5 / 9.0 %, 10900 16.0 / 15.0 %); 10200, held out, 4.5 % / 6.5 % falls on ours / MuJoCo at 0.0456 / 0.0462 m/s,
# 7.0 % under 8-12 N.s pushes and 7 / 10 / 20 / 40 / 57 % from 6 to 22 N.s: it recovers no better than the push-free run.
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
  push_impulse: [6.0, 14.0]     # the residual runs' pushes; _kl25.yaml: none (the only change)
  push_interval: [2.0, 6.0]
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
    desired_kl: 0.0025             # as _kl25.yaml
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
