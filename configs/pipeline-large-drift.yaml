# pipeline.yaml for surveys with large drift (tens of metres accumulated, beyond ICP's basin):
# the same submaps, registration and graph, plus
#  - candidate pairs widened by 3 sigma of the odometry chain's horizontal uncertainty,
#    and looked for again at the poses solved so far,
#  - coarse alignment when the fine registration from the graph's prediction is rejected,
#  - the pose vote (on by default) deciding between disagreeing registrations of a submap,
#  - odometry sigmas and a rotation bound that admit the heading error flipping between
#    reciprocal lines.
# docs/results.md "Large drift and coarse alignment" measures it.
num_threads: 2
submaps:
  split: turns
  # m: three submaps per 800 m line. A rigid submap cannot follow the dead-reckoning
  # bending along a whole line (0.24 m RMS, 0.65 m max on seed 1); measured in
  # docs/results.md: 260 m gives 1.03-1.19x the consistency floor, 900 m 1.20-1.30x.
  max_length: 260
  max_pings: 5000
registration:
  method: gicp
  max_correspondence_distance: 2.0   # m
  max_iterations: 100
  voxel_size: 0.5        # m
  four_dof: true
  # The default 1e-3 treats directions with < 0.1 % of the strongest information as
  # degenerate (safe on unknown, possibly flat seabed). Here the 5-15 cm seabed texture
  # gives x, y about 1e-4 of z's information, which ~50k points still pin to centimetres:
  # 1e-5 lets the registration use it (docs/results.md: ATE and consistency both improve).
  degeneracy_ratio: 1.0e-5
validation:
  # Pairwise loop consistency: bound on a pair's cycle chi2 (4 DOF). The 99.9 % bound
  # (18.47) also rejected 3 real pockmarks loops (cycle chi2 25-30: the factor floors
  # model the submaps' DR bending only roughly); injected wrong loops score 150-6600.
  # 40 keeps every real loop and rejects every injected one (docs/results.md).
  loop_consistency_chi2: 40
  # The heading error flips between reciprocal lines by twice the compass deviation
  # (several degrees with large drift): 3 sigma of the odometry yaw over 260 m.
  max_rotation_jump: 10  # deg
overlap:
  uncertainty_sigmas: 3  # sigma
  max_dilation: 40       # m
  predicted_poses: true  # also pairs that overlap at the poses solved so far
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
