# PPO from scratch on Rh1Walk-v1 with Ray RLlib (new API stack): the env and update settings of
# configs/rsl_rl/scratch.yaml (64 robots × 32 steps = 2048 samples per update, 5 epochs × 4 minibatches,
# MLP [256, 128] ELU), so that the two trainers compare step for step.
# Samples per update = max(1, num_env_runners) × envs_per_runner × rollout_fragment_length.
seed: 0
num_env_runners: 0             # Ray actors stepping the env; 0: the driver samples (fastest on one machine:
                               # docs/scaling.md); on a cluster --num-env-runners K
envs_per_runner: 64            # robots per env runner, stepped in one compiled call
rollout_fragment_length: 32    # steps per robot per update
cpus_per_env_runner: 1         # Ray CPUs each env runner reserves; also its numba and torch threads
num_learners: 0                # 0: one learner in the driver; k > 0: k learner actors (data-parallel)
max_iterations: 1000
max_minutes: null              # wall-clock budget; null: none
checkpoint_interval: 50        # iterations between checkpoints (a last one is always written)
torch_threads: 2               # the learner's torch threads
max_episode_length: 1000       # 20 s; a robot that reaches it is truncated and reset
sampler: native                # native: agents.rllib_runner.NativeEnvRunner (arrays); rllib: RLlib's SingleAgentEnvRunner
env:                           # Rh1Walk-v1 keyword arguments (configs/env.yaml fields)
  action_mode: pose
  residual_scale: 0.5          # rad at a = ±1 about the standing pose
  feedforward: false
  reference_init: [0.0, 6.0]   # s into the reference walk at reset (reference state initialisation)
ppo:                           # RLlib PPOConfig.training() fields
  num_epochs: 5
  num_minibatches: 4           # minibatch_size = samples per update / num_minibatches
  lr: 1.0e-3
  gamma: 0.99
  lambda_: 0.95
  clip_param: 0.2
  vf_loss_coeff: 1.0
  vf_clip_param: 10000.0       # value targets of a 1000-step episode are far above RLlib's default of 10
  entropy_coeff: 0.005
  grad_clip: 1.0
  use_kl_loss: false
model:                         # RLlib DefaultModelConfig fields
  fcnet_hiddens: [256, 128]
  fcnet_activation: elu
  vf_share_layers: false
  init_std: 0.3                # ours: the policy's initial action std (RLlib's default head starts near 1)
