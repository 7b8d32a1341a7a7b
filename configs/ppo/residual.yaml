# PPO on Rh1Walk-v0 with residual joint targets (the default baseline): the env's zero action
# already walks the reference (PD + feed-forward), `base: scripted` adds the scripted controller's
# ZMP stabiliser, and the policy learns corrections on top of both (residual policy learning):
# 21 joint residuals and 2 pelvis-shift residuals fed to the stabiliser. Trained under random
# pushes on the pelvis so that it learns to recover from them. agents/pretrained/residual_ppo.zip
# is this run's final model (docs/baselines.md).
seed: 5
total_timesteps: 3000000        # 7 min on a 2-core CPU (412 s)
n_envs: 64                      # robots in the native batched env (one compiled call per step)
base: scripted                  # none | scripted: added to the policy's action (agents.scripted.ScriptedPolicy)
policy_gain: 0.1                # joint residual: action = scripted + 0.1 × policy[:21] (0.2 fell on flat floor)
shift_gain: 0.03                # m: policy[21:23] × 0.03 is added to the stabiliser's pelvis-shift target
env:                            # Rh1Walk-v0 keyword arguments (configs/env.yaml fields)
  action_mode: residual
  push_impulse: [6.0, 14.0]     # N·s, drawn per push
  push_interval: [2.0, 6.0]     # s between pushes: calm stretches too (2–4 s only: flat-floor falls)
ppo:                            # stable_baselines3.PPO arguments
  learning_rate: 1.0e-4
  n_steps: 128
  batch_size: 4096
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [128, 128]
    log_std_init: -2.3          # σ = 0.1: small exploration. With the scripted base and σ = 0.37 (log_std -1)
                                # all 128 of 128 episodes under the training pushes fell (23 at σ = 0.1,
                                # 15 with no noise): PPO learnt in a regime unlike the deterministic evaluation
vecnormalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  gamma: 0.99
eval:                           # EvalCallback: seeded episodes under the same pushes
  freq: 100000                  # env steps (all robots together)
  episodes: 64                  # fewer cannot rank these policies (one fall in 8 is 12 %)
  n_envs: 32                    # robots of the evaluation's native batched env
checkpoint_freq: 500000
