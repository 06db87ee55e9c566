# BARN-like obstacle field: a 30 x 30 lattice of 0.15 m cells (4.5 m square), initial fill 0.25,
# four smoothing iterations of BARN's cellular automaton (Perille et al. 2020).
name: cave_01
generator: {type: cave, seed: 9, cells_x: 30, cells_y: 30, cell_size: 0.15, resolution: 0.05,
            fill: 0.25, smoothing_iterations: 4, min_start_goal_distance: 3}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 60
