# Stage 1 of a from-scratch run on converged contact with more samples per minute: configs/rsl_rl/scratch_fine.yaml
# (0.5 ms step, K_t 3e6 N/m, D_t 500 N s/m; absolute joint targets, no feed-forward, no scripted controller) with the
# update settings that docs/baselines.md chose for the residual by wall-clock time to its goal (residual_b4096_e3m2:
# 128 robots x 32 steps, 3 epochs x 2 minibatches). scratch_fine's 2 hours gave 31.6M samples and 11.5 % falls held
# out (its stage 1's training episodes: 0.33 fell over its last 200 iterations); the question is whether the
# samples or the updates per sample limit it at 0.5 ms.
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_fine_e3m2.yaml
# Then scratch_fine_e3m2_smooth.yaml for the remaining 71 minutes (its header has the commands).
# Stage 1 as run (2026-12-21, alone on the cores): 49.0 min, 18.4M steps at 6,274 steps/s (scratch_fine: 11.6M at
# 3,959); 0.17 of the ended training episodes fell over its last 200 iterations (scratch_fine: 0.33, rsl_scratch.pt at
# 1 ms: 0.16). Tuning seeds 500-519 (rh1 eval --backend ours mujoco --policy runs/rsl_scratch_fine_e3m2/final_model.pt
# runs/rsl_scratch_fine/final_model.pt --episodes 20 --seed 500 --conditions commands): 2 / 8 falls of 20 on ours /
# MuJoCo at 0.070 / 0.076 m/s (scratch_fine's stage 1: 3 / 7 at 0.094 / 0.092). Curve: docs/curves/rsl_scratch_fine_e3m2.csv.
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
