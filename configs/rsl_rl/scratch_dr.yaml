# A from-scratch run on randomised contact (issue 13 item 1, issue 15), stage 1 of 2: configs/rsl_rl/scratch.yaml
# (absolute joint targets, no feed-forward, no scripted controller) with the 64 robots in 4 groups of 16, each
# group its own floor stiffness K_f and damping K_d, friction mu, tangential spring K_t, joint-stop frequency
# and time step (sim_groups; fixed per robot for the run, as legged_gym draws friction per env). The earlier
# from-scratch policies fall on MuJoCo because they lean on one contact's quirks: the 1 ms step's answer to
# stamping impacts, our joint stops' stiffness, our tangential spring (docs/sim2sim.md); MuJoCo samples are
# slow (about 800 steps/s beside the learner), ours are not. The ranges span the random floors of rh1 eval
# (K_f 5e4-2e5 N/m, K_d 50-200 N s/m, mu 0.5-1.0), K_t 1e4-1e6 N/m (10x either way), stops at 50-200 rad/s
# (default 100) and 0.5 ms beside 1 ms, each group a different corner, no MuJoCo robot in the batch.
# Four groups, not more: each group is one more simulator call and one more env step in Python per control
# step. Measured with zero actions, per batch step: 8 groups of 8, 14.9 ms; 4 groups of 16, 7.5-7.9 ms; one
# batch of 64, 4.3-6.0 ms (a noisy machine). A first try with 8 groups trained at about 2,000 steps/s over
# iterations 120-230, where rsl_scratch.pt had 4,800; it was stopped after 3 minutes.
# Then scratch_dr_smooth.yaml for the remaining 71 minutes, resumed from this stage's checkpoint:
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_dr.yaml
#   mkdir -p runs/rsl_scratch_dr_smooth && cp runs/rsl_scratch_dr/curve.csv runs/rsl_scratch_dr_smooth/
#   rh1 train --trainer rsl_rl --config configs/rsl_rl/scratch_dr_smooth.yaml --resume runs/rsl_scratch_dr/final_model.pt
# Stage 1 as run (2026-12-20, alone on the cores): 49.0 min, 9.6M steps at 3,268 steps/s; 0.48 of the ended training
# episodes fell over its last 200 iterations (rsl_scratch.pt: 0.16). On tuning seeds 500-519: 4 / 20 falls on ours,
# 20 / 20 on MuJoCo (rsl_scratch.pt 0 / 20 and 20 / 20). Curve: docs/curves/rsl_scratch_dr.csv. After stage 2
# (scratch_dr_smooth.yaml): 12 / 100 on ours, 74 / 100 on MuJoCo on tuning seeds 500-599; not shipped (docs/sim2sim.md).
seed: 0
n_envs: 64                     # robots in the native batched env
max_iterations: 50000
max_minutes: 49                # stage 1 of the 2-hour budget, as scratch.yaml's rsl_scratch.pt
max_episode_length: 1000       # 20 s
torch_threads: 2
init_at_random_ep_len: true    # spread the first time-outs (rsl_rl's runner option)
sim_groups:                    # 4 groups of 16 robots on ours, each its own contact (configs/sim.yaml fields that change)
  - {robots: 16}                                                   # the default contact, 1 ms
  - {robots: 16, sim: {floor: {stiffness: 5.0e+4, damping: 50.0, friction: 0.6, tangential_stiffness: 1.0e+4},
                       simulation: {limit_frequency: 70.0}}}
  - {robots: 16, sim: {floor: {stiffness: 2.0e+5, damping: 200.0, friction: 1.0, tangential_stiffness: 1.0e+6,
                               tangential_damping: 300.0}, simulation: {limit_frequency: 150.0}}}
  - {robots: 16, sim: {floor: {stiffness: 7.0e+4, damping: 150.0, friction: 0.5, tangential_stiffness: 3.0e+4},
                       simulation: {dt: 5.0e-4, limit_frequency: 200.0}}}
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
