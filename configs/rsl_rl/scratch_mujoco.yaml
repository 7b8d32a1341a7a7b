# Stage 2 of a from-scratch run, on MuJoCo (issue 15): configs/rsl_rl/scratch_smooth.yaml's rewards and
# update settings, the same 71 minutes after configs/rsl_rl/scratch.yaml's 49-minute checkpoint
# (rsl_scratch.pt), but the robots are simulated by the MuJoCo backend (backend: mujoco). The stage 2 on
# ours (rsl_scratch_smooth.pt) walks on ours and falls on MuJoCo in 200 of 200 episodes (docs/sim2sim.md);
# this is the same stage with the other simulator, to be judged on both. MuJoCo × 64 robots steps about
# 36x slower than ours on 2 cores (~900 env steps/s), so the 71 minutes held 2.9M samples (ours: 27M in
# scratch_smooth's stage).
#   mkdir -p runs/rsl_scratch_mujoco && cp docs/curves/rsl_scratch.csv runs/rsl_scratch_mujoco/curve.csv
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_mujoco.yaml --resume runs/retired/rsl_scratch.pt
# Result (docs/sim2sim.md, not shipped): 71 min (2.9M steps, 691 steps/s), then --resume … --minutes 45 (2.3M);
# held out (seeds 11000-11199) 3.0 % falls on ours, 17.0 % on MuJoCo (the 49-min start: 4.0 % and 100 %).
seed: 0
n_envs: 64
max_iterations: 50000
max_minutes: 71
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true    # only used on a fresh start (not on --resume)
env:
  backend: mujoco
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
