# The run config of rsl_scratch_fine_e3m2_bound4_mixed_kl25.pt: configs/rsl_rl/scratch_fine_e3m2_bound.yaml (49 min on
# converged contact, 0.5 ms and K_t 3e6 N/m, 128 robots x 32 steps, 3 epochs x 2 minibatches, the action_bound term at
# 1.0 from the first iteration), then configs/rsl_rl/scratch_fine_e3m2_bound4_mixed_kl25.yaml (stage 2 with the last 16
# of the 128 robots on MuJoCo, action_bound 4.0 and desired_kl 0.0025) resumed from its final checkpoint, in three
# sittings (resumed from model_8200.pt and model_10100.pt; curve.csv counts only the training kept). The checkpoint is
# the final one (iteration 10725): 71.0 min into stage 2, 120.0 min of training in all (7200.7 s: the runner stops at
# the first iteration past max_minutes, 0.7 s over the 2-hour budget), 43.9M env steps (14.5M in stage 2, an eighth on
# MuJoCo). It was chosen among the final checkpoint, those nearest 50 and 60 minutes into stage 2 (9500, 10100) and
# the average of the last 5 (fixed before training) on tuning seeds 500-699 (docs/sim2sim.md), then played once on the
# held-out seeds 11000-11199 (0 % / 1.0 % falls on ours / MuJoCo) and once on seeds 30000-30199, used for nothing
# before (0 % / 0 %).
seed: 0
n_envs: 128
max_iterations: 50000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 71
mujoco_envs: 16
sim_groups: null
teacher: null
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init:
  - 0.0
  - 6.0
  sim_config:
    simulation:
      dt: 0.0005
    floor:
      tangential_stiffness: 3000000.0
      tangential_damping: 500.0
  reward_weights:
    velocity_mean: 2.0
    yaw_rate_mean: 1.0
    action_rate: 0.5
    joint_limits: 2.0
    foot_slip: 0.3
    torque: 0.5
    action_bound: 4.0
  reward_scales:
    velocity_mean: 0.1
    yaw_rate_mean: 0.2
runner:
  num_steps_per_env: 32
  save_interval: 100
  obs_groups:
    actor:
    - policy
    critic:
    - critic
  algorithm:
    class_name: PPO
    num_learning_epochs: 3
    num_mini_batches: 2
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.005
    learning_rate: 0.001
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.0025
  actor:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
    distribution_cfg:
      class_name: GaussianDistribution
      init_std: 0.3
  critic:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    activation: elu
    obs_normalization: true
