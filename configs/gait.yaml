# Walking-pattern defaults for rh1_env.gait (ZMP preview control, Kajita et al. ICRA 2003).
# Flat mapping of GaitParams fields; every field is checked on load and a wrong one raises
# GaitConfigError naming it. SI units, angles in rad; world z up, x forward, y left.
# Walking speed = step_length / (t_single + t_double) = 0.16 / 0.85 ≈ 0.19 m/s (Rh-1: 0.7 km/h = 0.19 m/s).

# Footsteps
n_steps: 20                 # steps along the path; one more closing step brings the feet side by side
step_length: 0.16           # m, advance of the mid-path per step (chord length; a stride is 2 steps)
step_width: 0.18            # m, lateral distance between the two sole centres (Rh-1 home: 2 × 0.09)
turn_per_step: 0.0          # rad, heading change per step (+ = left turn); |value| ≤ π/4
step_height: 0.04           # m, peak sole height of the swing foot above the floor
first_swing: right          # left | right: the foot that moves first

# Timing
t_single: 0.7               # s, single support (one foot swings)
t_double: 0.15              # s, double support (ZMP shifts linearly between the feet)
t_start: 1.6                # s, standstill at the start (ZMP at mid-feet; ≥ preview_time keeps the COG still at t = 0)
t_end: 1.6                  # s, standstill at the end (ZMP back at mid-feet)

# Cart-table model and preview controller
com_height: 0.66            # m, cart-table height z_c (COG height above the floor)
dt: 0.005                   # s, sample time of every trajectory and of the discrete controller
preview_time: 1.6           # s, preview horizon (N = preview_time / dt samples)

# Swing-foot interpolation
swing_profile: cycloid      # cycloid | quintic (both start and land with zero velocity)

# Foot box (support polygon), centred on the sole frame
foot_length: 0.22           # m, along the foot's x
foot_width: 0.13            # m, along the foot's y

# Initial mid-feet pose on the floor (world frame)
x0: 0.0                     # m
y0: 0.0                     # m
yaw0: 0.0                   # rad

# Kinematic limits: what the legs reach at com_height 0.66 m and the timing above, measured through
# generate_reference (docs/gait.md, "Kinematic limits"): the largest value whose IK residuals stay
# ≤ 1 mm / 1 mrad, with every leg joint ≥ 0.02 rad inside its URDF limit and the reference's leg joint
# speeds within the URDF velocity limits (4 rad/s), at t_single 0.7 s and at min_t_single 0.5 s.
# GaitParams rejects a gait beyond them; GaitParams.check_step(...) checks one commanded step.
max_step_length: 0.21       # m, |step_length| forward or backward, and |step_length| + step_width/2·|turn_per_step|
                            # (the outer foot in a turn); binding: the rear ankle pitch (−0.8 rad), 0.020 rad left at
                            # 0.21 m; at 0.25 m it sits on its limit, at 0.26 m the IK misses the sole tilt by 2.5 mrad
max_side_step: 0.22         # m, lateral advance of the mid-path in one step (leading foot lands step_width + side_step
                            # from the other); binding: the joint speeds at t_single 0.5 s (97 % of 4 rad/s at 0.22 m);
                            # the leg reach alone goes to 0.28 m (ankle roll)
max_turn_per_step: 0.35     # rad (20°), |turn_per_step| (≤ π/4): the legs reach π/4, but turning in place the toes of
                            # the landed feet overlap from 0.36 rad at step_width 0.17 m (0.45 rad at 0.18 m)
min_t_single: 0.5           # s, shortest single support a planner may use for speed (dt ≤ min_t_single ≤ t_single):
                            # a max_step_length step at 0.5 s keeps the leg joint speeds at 95 % of the URDF limit
                            # (105 % at 0.45 s); top speed 0.21 / (0.5 + 0.15) = 0.32 m/s (0.25 m/s at t_single 0.7)
