# Stage 2 of configs/rsl_rl/scratch_fine_e3m2_bound.yaml with both changes that helped: the action_bound weight 4.0 of
# scratch_fine_e3m2_bound4_mixed_kl.yaml (1,523 J/m against 2,683, but its stage end unsteady: held out 6.0 % / 9.5 %
# falls) and the desired_kl 0.0025 of scratch_fine_e3m2_bound_mixed_kl25.yaml (shipped; 1.5 % / 2.5 %). The average
# of bound4's last five checkpoints (benchmarks/average_checkpoints.py) fell in 3.5 % / 5.5 % held out at 1,049 J/m;
# this asks whether smaller updates steady that stage's end as they did the 1.0 bound's.
# Candidates fixed before training: final, the checkpoints nearest 50 and 60 min into the stage
# (benchmarks/pick_checkpoint.py), and the average of the last 5 saved checkpoints; the rule of pick_checkpoint.py
# on tuning seeds 500-699, the pick played once on 11000-11199.
#   mkdir -p runs/rsl_scratch_fine_e3m2_bound4_mixed_kl25 && cp runs/rsl_scratch_fine_e3m2_bound/curve.csv runs/rsl_scratch_fine_e3m2_bound4_mixed_kl25/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_bound4_mixed_kl25.yaml --resume runs/rsl_scratch_fine_e3m2_bound/final_model.pt
# Trained in three sittings. 2026-12-22 01:38-02:02 UTC: stopped by hand at 22.7 of its 71 min (model_8200.pt, 4.15M steps),
# when the machine slowed threefold (rsl_rl's learning time per iteration 0.11 -> 0.45-0.54 s); resume with
#   rh1 train … --resume runs/rsl_scratch_fine_e3m2_bound4_mixed_kl25/model_8200.pt --minutes 48.29
# which was done at 02:05 until the session's end stopped it again; resumed from model_10100.pt with --minutes 10.456
# (71 - (its curve.csv wall_s - 2940.1) / 60) at 02:47. 71.0 min, 14.5M steps in the stage; 120.0 min in all
# (7200.7 s), 43.9M steps.
# Result (agents/pretrained/rsl_scratch_fine_e3m2_bound4_mixed_kl25.pt, docs/sim2sim.md): the rule picked the final
# checkpoint (tuning 0 / 1 falls of 200 on ours / MuJoCo; the average of the last 5: 2 / 3); held out (11000-11199)
# 0 % / 1.0 % at 0.041 / 0.040 m/s and 1,890 J/m; on seeds 30000-30199, used for nothing before, 0 % / 0 %.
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
                   torque: 0.5, action_bound: 4.0}  # as bound4_mixed_kl.yaml (_kl25.yaml: 1.0)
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
    desired_kl: 0.0025             # bound4_mixed_kl.yaml: 0.005 (the only change), as _kl25.yaml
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
