# Noisy multibeam data (many spikes, water-column clutter), e.g. `bathyslam simulate
# --noise noisy`: the pockmarks preset plus the full cleaning chain. For a ship survey
# add the submap settings of configs/pipeline.yaml (--set submaps.max_length=900
# --set submaps.max_pings=5000).
num_threads: 2
submaps:
  split: turns
  max_length: 260        # m
filters:
  # mls with max_shift 0.05 m: on the noisy full pockmarks survey the submap ATE drops from
  # 1.86 m (without mls) to 0.40 m, on the default-noise one it stays at 0.39 m (0.40 m
  # without); max_shift 0.1 m made the default-noise ATE 0.64 m (docs/results.md, Filters).
  order: [gates, spike, sor, time, mls]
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
    max_shift: 0.05      # m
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
