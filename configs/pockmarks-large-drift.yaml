# pockmarks.yaml for surveys with large drift (tens of metres, beyond ICP's basin):
# coarse alignment before GICP and candidate pairs widened by 3 sigma of the odometry
# chain's horizontal uncertainty. The odometry sigmas state the poorer dead reckoning.
num_threads: 2
refine_passes: 1         # register every pair again from the solved poses (docs/results.md)
submaps:
  split: turns
  max_length: 130        # m: half of pockmarks.yaml (less drift bends a submap)
overlap:
  uncertainty_sigmas: 3  # sigma
  max_dilation: 40       # m
registration:
  method: gicp
  max_correspondence_distance: 2.0   # m
  max_iterations: 100
  voxel_size: 0.5        # m
  four_dof: true
coarse:
  method: auto
  search_radius: 40      # m
  yaw_range: 15          # deg
odometry:
  sigma_xy_per_m: 0.03   # m/m
  sigma_yaw_per_sqrt_m: 0.2    # deg/sqrt(m): compass deviation flips the heading error between reciprocal lines
graph:
  dof: 4
  loss: cauchy
  loss_scale: 3.0
evaluation:
  cell_size: 1.0         # m
output:
  dem_cell_size: 1.0     # m
