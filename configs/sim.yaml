# Simulator defaults: the floor of seed paper §IV-B, contact points and integration.
# Every field is checked on load; a wrong one raises an error that names it.
floor:
  model: coulomb              # coulomb (default: static friction, slip at μ) | paper (viscous −K_d v)
  height: 0.0                 # floor plane z, m
  stiffness: 1.0e+5            # K_f, N/m per contact point (50 kg on 8 points: ≈ 0.6 mm static sink)
  damping: 100.0              # K_d, N·s/m per point, normal (and tangential in the paper model)
  friction: 0.8               # μ, rubber sole on a hard floor
  tangential_stiffness: 1.0e+5 # K_t, N/m per point: the anchor spring of the coulomb model
  tangential_damping: 100.0   # D_t, N·s/m per point
contacts:
  frames: [l_sole, r_sole]    # one foot per frame; points on its body's collision box
  grid: [2, 2]                # nx × ny points on the sole's bottom face (2 × 2 = the 4 corners)
simulation:
  dt: 0.001                   # s; the paper's Table II compares Euler and Runge–Kutta
  integrator: euler           # euler (semi-implicit, joint damping implicit) | rk4
  max_speed: 1.0e+3            # a |v| entry above this (m/s or rad/s) is reported as divergence
  limit_frequency: 100.0      # joint stops beyond the URDF limits, per joint from its inertia I_j:
  limit_damping_ratio: 0.7    #   k = I_j ω², d = 2 ζ I_j ω (ω rad/s, ζ)
