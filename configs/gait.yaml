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
