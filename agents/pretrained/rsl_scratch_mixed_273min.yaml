# The run config of rsl_scratch_mixed_273min.pt: rsl_scratch_mixed_3h.pt (180 min) trained on for 93 more minutes
# with 32 of its 64 robots on MuJoCo, in two resumes of the same run: rh1 train --trainer rsl_rl --config
# configs/rsl_rl/scratch_mixed32.yaml --resume runs/rsl_scratch_mixed32/final_model.pt --minutes 65, then the
# same with --minutes 28 (seed 0; 273 min of training in all, past issue 13's 2-hour budget: a sim-to-sim
# policy). Its final checkpoint, chosen over the 245-minute one on tuning seeds 500-599 (both simulators), is
# this file's policy; rh1 eval and rh1 view rebuild its env from this config.
seed: 0
n_envs: 64
max_iterations: 50000
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
max_minutes: 60
mujoco_envs: 32
env:
  action_mode: pose
  residual_scale: 0.5
  feedforward: false
  reference_init:
  - 0.0
  - 6.0
  reward_weights:
    velocity_mean: 2.0
    yaw_rate_mean: 1.0
    action_rate: 0.5
    joint_limits: 2.0
    foot_slip: 0.3
    torque: 0.5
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
    num_learning_epochs: 5
    num_mini_batches: 4
    clip_param: 0.2
    gamma: 0.99
    lam: 0.95
    value_loss_coef: 1.0
    entropy_coef: 0.005
    learning_rate: 0.001
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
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
