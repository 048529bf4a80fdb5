# AUV survey over pockmarks: ~60-70 m deep, 20-28 m altitude, 4-DOF graph.
num_threads: 2
submaps:
  split: turns
  max_length: 260        # m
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
graph:
  dof: 4
  loss: cauchy
  loss_scale: 3.0
evaluation:
  cell_size: 1.0         # m
output:
  dem_cell_size: 1.0     # m
