# The residual of configs/rsl_rl/residual.yaml with early termination on tracking (DeepMimic: an episode
# ends when the COG strays 10 cm from the reference's, so that no weighting lets the policy walk a gait of
# its own, which the shipped residual does, 229 mm RMS from the reference COG), the stride-mean velocity
# reward and the action-rate penalty of configs/rsl_rl/scratch_smooth.yaml. 30 min budget.
# Result: worse, not shipped (docs/baselines.md): 30.0 min, 13.4M steps (7,471 steps/s); episodes still ended at
# ~500 steps by the 10 cm bound after 30 min; played once on seeds 11000-11199 without the bound it fell in
# 68.5 % of the commanded episodes (rsl_residual.pt: 17.5 %). Curve: docs/curves/rsl_residual_smooth.csv.
seed: 0
n_envs: 64
max_iterations: 20000
max_minutes: 30                # the budget: stop after 30 min of training, keep the model
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
env:
  action_mode: residual
  residual_scale: 0.1            # rad at a = ±1: the scripted stabiliser's corrections are 0.01-0.05 rad
  feedforward: true
  reference_init: [0.0, 6.0]
  push_impulse: [6.0, 14.0]
  push_interval: [2.0, 6.0]
  max_com_error: 0.1             # m: early termination on tracking (training only; rh1 eval does not use it)
  reward_weights: {velocity_mean: 1.0, action_rate: 0.5}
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
    entropy_coef: 0.0
    learning_rate: 5.0e-4
    max_grad_norm: 1.0
    schedule: adaptive
    desired_kl: 0.01
  actor:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
    distribution_cfg: {class_name: GaussianDistribution, init_std: 0.2}
  critic:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
