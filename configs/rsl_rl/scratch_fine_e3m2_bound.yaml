# Stage 1 of a from-scratch run with the action_bound term on from the first iteration: configs/rsl_rl/scratch_fine_e3m2.yaml
# (0.5 ms, K_t 3e6 N/m, 128 robots x 32 steps, 3 epochs x 2 minibatches, 49 minutes) plus action_bound at weight 1.0,
# -mean_j max(|a_j| - 1, 0)^2 of the actions before the env clips them to ±1. The 0.5 ms from-scratch policies trained
# without it hold 67-73 % of their action components beyond the bound, where no reward reaches the Gaussian's mean
# (both hip yaws and the waist yaw among them: the 0.5 rad pelvis twist of docs/sim2sim.md). Beyond the bound the
# clipped action is the same, so the term costs no reachable behaviour; it keeps the means where the rewards see them.
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2_bound.yaml
# Then scratch_fine_e3m2_bound_mixed.yaml for the remaining 71 minutes (its header has the command).
# Stage 1 as run (2026-12-21, alone on the cores, on a machine faster than the earlier runs'): 49.0 min, 29.4M steps
# at 10,014 steps/s (scratch_fine_e3m2.yaml: 18.4M at 6,274); 0.026 of the ended training episodes fell over its last
# 200 iterations. Curve (both stages): docs/curves/rsl_scratch_fine_e3m2_bound.csv.
seed: 0
n_envs: 128                    # 128 robots x 32 steps = 4096 samples per update (scratch_fine: 64, 2048)
max_iterations: 50000
max_minutes: 49                # stage 1 of the 2-hour budget, as scratch.yaml's rsl_scratch.pt
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
mujoco_envs: 0                 # the last this many of n_envs simulated by MuJoCo: a mixed batch (docs/sim2sim.md)
env:                           # Rh1Walk-v1 keyword arguments (configs/env.yaml fields)
  action_mode: pose
  residual_scale: 0.5          # rad at a = ±1 about the standing pose
  feedforward: false
  reference_init: [0.0, 6.0]   # s into the reference walk at reset (reference state initialisation)
  sim_config:                  # configs/sim.yaml fields that change (over the defaults)
    simulation: {dt: 5.0e-4}
    floor: {tangential_stiffness: 3.0e+6, tangential_damping: 500.0}
  reward_weights: {action_bound: 1.0}  # the only change from scratch_fine_e3m2.yaml
runner:                        # rsl_rl OnPolicyRunner train_cfg, passed as it is
  num_steps_per_env: 32
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 3         # scratch_fine: 5 epochs x 4 minibatches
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
