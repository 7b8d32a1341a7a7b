# Rh1Walk-v0 and v1: every field is a constructor argument of rh1_env.Rh1WalkEnv of the same name
# (nested sections flatten: reward.zmp -> reward_weights["zmp"]). A wrong field raises an
# error that names it.
control_frequency: 50          # Hz: one env step = 1 / 50 s = 20 physics substeps at dt = 1 ms
action_mode: residual          # residual (targets = reference + scale·a) | absolute (targets in the joint ranges) |
                               # pose (targets = the standing pose + scale·a: no reference in the action) | torque
residual_scale: 0.25           # rad at a = ±1, residual and pose modes
reference_init: [0.0, 0.0]     # v1: an episode starts t0 ~ U(range) s into its reference walk, at its pose and
                               # velocity (reference state initialisation, DeepMimic); [0, 0]: standing
capture_point:                 # v1: capture-point stepping. At each step commit, the step moves by
  gain: 0.0                    #   gain × (|Δξ| − deadband) along Δξ, Δξ = measured − reference capture point
  deadband: 0.03               #   ξ = c + ċ/ω (m); at most max (m). gain 0: off (the default)
  max: 0.15
step_action: 0.0               # v1: m of step offset at a = ±1 of two more action numbers (the next step's offset
                               # ahead and to the left of the pelvis heading, moved at commit and lift-off
                               # within the step limits; added to capture_point's); 0: off (21 actions)
step_action_deadband: 0.0      # v1: a step action of norm up to this moves nothing, the rest is rescaled to reach
                               # step_action at ±1 (docs/gait.md); 0: none
feedforward: true              # add the reference's contact-consistent inverse-dynamics torques (residual, absolute)
kp_leg: 2000.0                 # joint PD, N·m/rad (legs) — the scripted controller's gains
kd_leg: 40.0
kp_upper: 300.0                # arms and waist
kd_upper: 6.0
reset_noise_scale: 0.01        # rad and rad/s of uniform noise on the reference start (Humanoid-v5 style)
gait:                          # each reset draws a reference gait from these ranges (np_random)
  n_steps: [8, 8]              # integers, inclusive
  step_length: [0.06, 0.16]    # m
  step_width: [0.17, 0.20]     # m
  turn_per_step: [-0.15, 0.15] # rad
  grid:                        # draws are rounded to this grid so that gaits can be cached
    step_length: 0.02
    step_width: 0.01
    turn_per_step: 0.05
  cache_size: 256              # reference gaits kept in memory (generating one takes ~0.3 s)
  cache_dir: null              # null: $RH1_WALK_CACHE or ~/.cache/rh1_walk; false: none. Gaits are kept
                               # there between runs, keyed by their parameters, the code and the robot
  timing: {}                   # Rh1Walk-v1: t_single, t_double, min_t_single (s) over configs/gait.yaml's 0.7, 0.15,
                               # 0.5, e.g. {t_single: 0.4, t_double: 0.15, min_t_single: 0.4}: a quicker rhythm
                               # (docs/gait.md, "Step timing"); the velocity measure's window follows the stride
commands:                      # Rh1Walk-v1: velocity commands (heading frame), drawn per robot from these ranges
  vx: [-0.1, 0.3]              # m/s forward (0.3 = 1.6 x the paper's 0.19; the planner shortens the step period)
  vy: [-0.1, 0.1]              # m/s to the left
  wz: [-0.4, 0.4]              # rad/s, + = left turn (draws whose outer foot would step too far are drawn again)
  zero_probability: 0.1        # share of draws that are zero: stand still
  interval: [4.0, 10.0]        # s between redraws
  start_delay: 0.7             # s from a command given while standing to the first weight shift (0.4: the
                               # COG starts so abruptly that the scripted controller falls in 12 % of episodes)
reward:                        # weights; each term is in info["reward_<name>"]
  zmp: 1.0                     # exp(-|p - p_ref|² / σ_zmp²)
  com: 1.0                     # exp(-|c - c_ref|² / σ_com²)
  joints: 0.5                  # exp(-|θ - θ_ref|² / σ_joint²)
  feet: 0.5                    # exp(-(|p_l - p_l*|² + |p_r - p_r*|²) / σ_feet²)
  progress: 1.0                # COG speed along the reference's direction / reference speed
  alive: 1.0                   # per step while not fallen
  torque: 0.1                  # -mean((τ / τ_max)²)
  energy: 0.01                 # -Σ|τ θ̇| dt per step (J)
  velocity: 1.0                # v1: exp(-|v - v_cmd|² / σ_velocity²), COG velocity in the heading frame
  yaw_rate: 0.5                # v1: exp(-(ω_z - ω_cmd)² / σ_yaw_rate²)
  velocity_mean: 0.0           # v1: exp(-|v̄ - v̄_cmd|² / σ²), means over the last reward_window s (a stride)
  yaw_rate_mean: 0.0           # v1: exp(-(ω̄_z - ω̄_cmd)² / σ²), the same window
  action_rate: 0.0             # v1: -mean((a_t - a_{t-1})²) over the joints
  joint_limits: 0.0            # v1: -Σ joint angle beyond the URDF limits (rad)
  foot_slip: 0.0               # v1: -Σ horizontal speed (m/s) of the soles carrying > 10 % m g
  contact_force: 0.0           # v1: -Σ max(f_z / m g - 1.5, 0) over the soles (impacts)
  heading: 0.0                 # v1: exp(-wrap(ψ - ψ_ref)² / σ²), pelvis yaw against the reference pelvis's
  action_bound: 0.0            # v1: -mean(max(|a| - 1, 0)²) of the actions before the env clips them to ±1
reward_scales:                 # σ of the tracking terms
  zmp: 0.05                    # m
  com: 0.05                    # m
  joints: 0.5                  # rad (norm over the 21 joints)
  feet: 0.05                   # m
  velocity: 0.25               # m/s (v1)
  yaw_rate: 0.3                # rad/s (v1)
  velocity_mean: 0.1           # m/s (v1)
  yaw_rate_mean: 0.2           # rad/s (v1)
  heading: 0.4                 # rad (v1)
reward_window: null            # s: the window of velocity_mean and yaw_rate_mean; null: one stride, agents.eval_v1's
                               # window (2 step periods: 1.7 s at configs/gait.yaml's timing; follows gait.timing)
disturbances:                  # horizontal pushes on the pelvis (evaluation, robust training)
  push_impulse: [0.0, 0.0]     # N·s, drawn per push; [0, 0]: no pushes
  push_interval: [2.0, 4.0]    # s between pushes (the first comes one draw after the reset)
  push_duration: 0.1           # s over which the push force acts
termination:
  min_pelvis_height: 0.45      # m
  max_com_error: 0.0           # v1: m; end the episode when the COG is this far from the reference's (0: off).
                               #   Early termination on tracking (DeepMimic), for training: not a fall
  max_tilt: 0.8                # rad between the pelvis z axis and the vertical
  non_foot_contact: true       # a link other than the feet on the floor ends the episode
