# Issue 13, item 2: the step-action run with a deadband (configs/rsl_rl/residual_step_db.yaml) on a quicker
# reference rhythm: single support 0.4 s instead of 0.7 (gait.timing, docs/gait.md "Step timing"). 57 % of the
# scripted controller's falls at 18 N·s follow a push toward the stance side, which only the next step can catch,
# a single support later; with 0.4 s the push-tuned scripted controller falls in 45 of 100 at 18 N·s on tuning
# seeds 600-699 (0.7 s: 68; capture-point stepping at 0.4 s: 41-42) and in 1 of 200 under 8-12 N·s pushes on
# 500-699 (0.7 s: 3). One change: the timing (the teacher walks the same quicker reference).
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/residual_step_fast.yaml
seed: 0
n_envs: 128                    # 128 robots × 32 steps = 4096 samples per update
max_iterations: 20000
max_minutes: 30                # the budget, the teacher phase included
max_episode_length: 1000
torch_threads: 2
init_at_random_ep_len: true
teacher:
  minutes: 10                  # DAgger (rsl_rl Distillation) for the first 10 minutes
  critic_warmup: 500           # then 500 PPO iterations (about 2 min) with the actor held while the critic learns
  learning_rate: 1.0e-3
  num_learning_epochs: 5
  gradient_length: 2           # one gradient step per 2 rollout steps (2 × 128 samples)
  max_grad_norm: 1.0
  # the best scripted gains under 8-12 N·s pushes on tuning seeds 500-699 (3 falls of 200, as three other
  # settings, with the lowest velocity error; default_gains_v1, k_com 0.4, k_zmp 0.5, leak 4: 4 of 100 on
  # 500-599); on the flat floor 0 of 200, 0.026 m/s (docs/baselines.md)
  gains: {k_com: 0.3, k_zmp: 0.6, leak: 3.0}
  step_gain: 1.0               # the teacher's step action: capture-point stepping, gain 1
env:
  action_mode: residual
  residual_scale: 0.1            # rad at a = ±1: the scripted stabiliser's corrections are 0.01-0.05 rad
  feedforward: true
  reference_init: [0.0, 6.0]
  step_action: 0.15             # m of step offset at a step action of ±1
  step_action_deadband: 0.3     # step actions of norm up to 0.3 move nothing
  gait_timing: {t_single: 0.4, t_double: 0.15, min_t_single: 0.4}   # s; configs/gait.yaml: 0.7, 0.15, 0.5
  push_impulse: [6.0, 18.0]
  push_interval: [2.0, 6.0]
runner:
  num_steps_per_env: 32
  save_interval: 100
  obs_groups: {actor: [policy], critic: [critic]}
  algorithm:
    class_name: PPO
    num_learning_epochs: 3
    num_mini_batches: 2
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
    distribution_cfg: {class_name: GaussianDistribution, init_std: 0.05}   # residual_dagger: 0.1
  critic:
    class_name: MLPModel
    hidden_dims: [256, 128]
    activation: elu
    obs_normalization: true
