# Noisy multibeam data (many spikes, water-column clutter), e.g. `bathyslam simulate
# --noise noisy`: the pockmarks preset plus the full cleaning chain. For a ship survey
# add the submap settings of configs/pipeline.yaml (--set submaps.max_length=900
# --set submaps.max_pings=5000).
num_threads: 2
submaps:
  split: turns
  max_length: 260        # m
filters:
  # mls (settings below) is not in the chain: it now costs ~6 s at full scale (~20 % of
  # the run), but with max_shift 0.1 m the smoothed submaps register to a worse ATE on
  # pockmarks-full (0.40 -> 0.64 m); max_shift 0.05 m gives 0.39 m (docs/results.md, Filters).
  order: [gates, spike, sor, time]
  gates:
    sonar_flags: true
    max_beam_angle: 0    # deg, 0 = off
  sor:
    k: 8
    n_sigma: 3.0
    min_ratio: 2.0
  time:
    pings: 3
    radius: 2.0          # m
    min_support: 1
  mls:
    radius: 2.0          # m
    order: 2
    max_shift: 0.1       # m
registration:
  method: gicp
  max_correspondence_distance: 2.0   # m
  max_iterations: 100
  voxel_size: 0.5        # m
  four_dof: true
graph:
  dof: 4
  loss: cauchy
  loss_scale: 3.0
evaluation:
  cell_size: 1.0         # m
output:
  dem_cell_size: 1.0     # m
