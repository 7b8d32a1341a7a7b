# PPO from scratch on Rh1Walk-v1 with rsl_rl: absolute joint targets about the fixed standing pose
# (action_mode pose: target = pose + 0.5 rad · a), no feed-forward torques, no scripted controller.
# The policy learns to walk the commands by tracking the online reference through the reward.
# What the field knows works (DeepMimic, legged_gym, Playground): reference state initialisation
# (episodes start 0-6 s into the reference walk), early termination (a fall ends the episode),
# an asymmetric critic (the critic also sees privileged state), observation normalisation.
seed: 0
n_envs: 64                     # robots in the native batched env
max_iterations: 50000
max_minutes: 120               # the budget: 2 hours of training (resumable: curve.csv adds up the wall time)
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
mujoco_envs: 0                 # the last this many of n_envs simulated by MuJoCo: a mixed batch (docs/sim2sim.md)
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
