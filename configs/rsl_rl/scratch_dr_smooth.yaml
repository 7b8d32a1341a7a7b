# Stage 2 of the from-scratch run on randomised contact (scratch_dr.yaml, issue 15): configs/rsl_rl/scratch_smooth.yaml's
# rewards and update settings for the remaining 71 minutes of the 2-hour budget, on scratch_dr.yaml's 4 contact
# groups. The same stage on the default contact alone is rsl_scratch_smooth.pt (0 / 200 falls on ours, 200 / 200
# on MuJoCo).
#   mkdir -p runs/rsl_scratch_dr_smooth && cp runs/rsl_scratch_dr/curve.csv runs/rsl_scratch_dr_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_dr_smooth.yaml --resume runs/rsl_scratch_dr/final_model.pt
# As run (2026-12-20/21, three sittings): 71.0 min, 15.0M steps at 3,512 steps/s. On tuning seeds 500-599 the final
# checkpoint falls in 12 / 100 on ours (0.050 m/s) and 74 / 100 on MuJoCo; model_11600 7 / 100 and 73 / 100. Not shipped
# (docs/sim2sim.md). Curve: docs/curves/rsl_scratch_dr_smooth.csv.
seed: 0
n_envs: 64
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
sim_groups:                    # 4 groups of 16 robots on ours, each its own contact (configs/sim.yaml fields that change)
  - {robots: 16}                                                   # the default contact, 1 ms
  - {robots: 16, sim: {floor: {stiffness: 5.0e+4, damping: 50.0, friction: 0.6, tangential_stiffness: 1.0e+4},
                       simulation: {limit_frequency: 70.0}}}
  - {robots: 16, sim: {floor: {stiffness: 2.0e+5, damping: 200.0, friction: 1.0, tangential_stiffness: 1.0e+6,
                               tangential_damping: 300.0}, simulation: {limit_frequency: 150.0}}}
  - {robots: 16, sim: {floor: {stiffness: 7.0e+4, damping: 150.0, friction: 0.5, tangential_stiffness: 3.0e+4},
                       simulation: {dt: 5.0e-4, limit_frequency: 200.0}}}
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
