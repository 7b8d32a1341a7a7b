# A from-scratch run on a quarter-MuJoCo batch from its first iteration (issue 13 item 1, issue 15), stage 1 of 2:
# configs/rsl_rl/scratch.yaml (absolute joint targets, no feed-forward, no scripted controller) with 16 of the 64
# robots on MuJoCo from the start (mujoco_envs: 16). It is rsl_scratch_mixed's run (49 minutes of scratch.yaml, then
# 71 of scratch_mixed.yaml, 16 of 64 on MuJoCo) with MuJoCo in the first stage too: about 5.8M MuJoCo samples in the
# 2 hours instead of 3.4M, and no gait learned on ours alone to unlearn. Half the batch from the start
# (scratch_mix.yaml) learned too slowly for lack of samples; a quarter keeps ours' pace (3,220 steps/s in
# rsl_scratch_mixed's stage 2). Then rsl_scratch_mixed's stage 2 itself (scratch_mixed.yaml: scratch_smooth.yaml's
# rewards, 16 of 64 on MuJoCo) for the remaining 71 minutes, resumed from this stage's checkpoint:
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_quarter.yaml
#   mkdir -p runs/rsl_scratch_quarter_smooth && cp runs/rsl_scratch_quarter/curve.csv runs/rsl_scratch_quarter_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_mixed.yaml --name rsl_scratch_quarter_smooth \
#     --resume runs/rsl_scratch_quarter/final_model.pt
# Stage 1 as run (2026-12-20, alone on the cores): 49.0 min, 5.7M steps at 1,952 steps/s, not the 3,220 of a walking
# batch (falling robots are slow on MuJoCo); over its last 200 iterations 0.68 of the ended training episodes fell
# (rsl_scratch.pt at 49 min on ours alone, 22.5M steps: 0.16). Stage 2 (two sittings: killed at 32 min, resumed
# from model_4600.pt for 38.75 min): 71.0 min, 7.9M steps at 1,865 steps/s, 13.7M (3.4M on MuJoCo) in the 2 hours;
# training falls 0.26 at its end. On tuning seeds 500-599 its final checkpoint falls in 0 / 100 on ours and 24 / 100
# on MuJoCo at 0.060 m/s: it misses both goals and is not shipped (docs/sim2sim.md; curve:
# docs/curves/rsl_scratch_quarter.csv, the whole run).
seed: 0
n_envs: 64                     # robots in the native batched env
max_iterations: 50000
max_minutes: 49                # stage 1 of the 2-hour budget, as scratch.yaml's rsl_scratch.pt
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
mujoco_envs: 16                # the last 16 robots on MuJoCo, 48 on ours (docs/sim2sim.md)
env:                           # Rh1Walk-v1 keyword arguments (configs/env.yaml fields)
  action_mode: pose
  residual_scale: 0.5          # rad at a = ±1 about the standing pose
  feedforward: false
  reference_init: [0.0, 6.0]   # s into the reference walk at reset (reference state initialisation)
runner:                        # rsl_rl OnPolicyRunner train_cfg, passed as it is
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
