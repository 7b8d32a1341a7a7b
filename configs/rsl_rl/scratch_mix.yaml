# A from-scratch run on a mixed batch from its first iteration (issue 13 item 1, issue 15), stage 1 of 2:
# configs/rsl_rl/scratch.yaml (absolute joint targets, no feed-forward, no scripted controller) with 32 of
# the 64 robots on MuJoCo from the start (mujoco_envs: 32), so the gait is learned on both contact models
# at once instead of learned on ours and then unlearned (rsl_scratch_mixed*: 49 minutes on ours first).
# 40 minutes, then stage 2 (scratch_mix_smooth.yaml) for the remaining 80 of the 2-hour budget. Not shipped: at 2 hours
# it falls in 4.5 % on ours and 31 % on MuJoCo, held out, slower to learn than rsl_scratch_mixed (docs/sim2sim.md).
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_mix.yaml
seed: 0
n_envs: 64                     # robots in the native batched env
max_iterations: 50000
max_minutes: 40                # stage 1 of the 2-hour budget (curve.csv adds up the wall time)
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
mujoco_envs: 32                # the last 32 robots on MuJoCo, 32 on ours (docs/sim2sim.md)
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
