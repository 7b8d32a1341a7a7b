# Stage 2 of a from-scratch run, the gentle variant (issue 15: a from-scratch policy that transfers to MuJoCo):
# resume configs/rsl_rl/scratch.yaml's checkpoint (rsl_scratch.pt, 49 min) for the remaining 71 minutes of the
# 2-hour budget with configs/rsl_rl/scratch_smooth.yaml's rewards, and against what rsl_scratch_smooth.pt leans
# on and MuJoCo does not reproduce (docs/sim2sim.md): its ankle in the joint stop, its stamping, its sliding soles
#  - joint_limits 20 (there: 2): the rad beyond the URDF limits, summed over the joints;
#  - contact_force 3 (new): each sole's vertical force beyond 1.5 body weights (rsl_scratch_smooth: 25 % of
#    its sole-steps are above, the scripted walk never);
#  - foot_slip 1.0 (there: 0.3).
# Result (docs/sim2sim.md): the penalised quantities fell, but it does not transfer (MuJoCo 9 / 10 falls) and
# falls more on ours than rsl_scratch_smooth; stopped after 33 of its 71 minutes, not shipped.
#   mkdir -p runs/rsl_scratch_gentle && cp docs/curves/rsl_scratch.csv runs/rsl_scratch_gentle/curve.csv
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_gentle.yaml --resume runs/retired/rsl_scratch.pt
seed: 0
n_envs: 64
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
  reward_weights: {velocity_mean: 2.0, yaw_rate_mean: 1.0, action_rate: 0.5, joint_limits: 20.0, foot_slip: 1.0,
                   torque: 0.5, contact_force: 3.0}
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
