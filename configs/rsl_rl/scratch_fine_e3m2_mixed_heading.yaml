# Stage 2 of configs/rsl_rl/scratch_fine_e3m2.yaml on the mixed batch of scratch_fine_e3m2_mixed.yaml (16 of 128
# robots on MuJoCo, 71 minutes of the 2-hour budget, the same rewards) plus the heading term (weight 1.0, sigma 0.4
# rad): exp(-wrap(psi - psi_ref)^2 / sigma^2), the pelvis yaw against the reference pelvis's. scratch_fine_e3m2_mixed
# transferred (held out 1.0 % / 1.0 % falls on ours / MuJoCo) but tracked at 0.054 m/s against issue 13's 0.05, in
# steady walking, with its pelvis 0.52 rad off the reference's (docs/sim2sim.md, "Where that error comes from"); a
# sharper velocity reward (scratch_fine_e3m2_mixed_vel.yaml) did not close it. This asks whether holding the heading
# does, in the same budget.
#   mkdir -p runs/rsl_scratch_fine_e3m2_mixed_heading && cp runs/rsl_scratch_fine_e3m2/curve.csv runs/rsl_scratch_fine_e3m2_mixed_heading/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_mixed_heading.yaml --resume runs/rsl_scratch_fine_e3m2/final_model.pt
# Run in one sitting alone on the cores: 71.0 minutes, 13.0M steps at 3,057 steps/s. Its final checkpoint (chosen on
# tuning seeds 500-699 from the fixed candidates final, 6700, 7200) held out (seeds 11000-11199, commands): 0.0 % falls
# on ours and 1.0 % on MuJoCo (it transfers), but 0.0656 / 0.0709 m/s, and its pelvis sits further from the
# reference's heading (0.66 rad), not closer: the offset is the policy's hip and waist yaw held at the action bound,
# where the clipped Gaussian gives no gradient (docs/sim2sim.md, "The heading term"). Not shipped.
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
                   torque: 0.5, heading: 1.0}
  reward_scales: {velocity_mean: 0.1, yaw_rate_mean: 0.2, heading: 0.4}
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
