# Motion settings for flexmm (every key is optional; see README "Motion configuration").
planner:
  planner: RRTConnect      # RRTConnect, RRTstar, PRMstar, BITstar, RRT, KPIECE1, BKPIECE1, InformedRRTstar
  range: 0.5               # rad, extension step (0: OMPL's default)
  time_limit: 1.0          # s per query
  simplify_rounds: 8       # shortcutting rounds (a count, no clock: seeded runs repeat; 0: none)
  resolution: 0.05         # rad between checked states while planning (paths are re-checked densely)
  validation_step: 0.01    # rad, dense check of the final path
ik:
  seeds: 12
  position_tolerance: 0.0001
  rotation_tolerance: 0.001
trajectory:
  velocity_scaling: 0.5
  acceleration_scaling: 0.5
  collaborative: false     # true caps every point of the arm at 0.25 m/s (ISO 10218-1 reduced speed)
navigation:
  time_limit: 2.0
  padding: 0.05            # m kept from fixtures while driving
execution:
  tracking_tolerance: 0.05
