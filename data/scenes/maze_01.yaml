# A perfect maze of 10 x 10 cells with 1.2 m corridors and 0.1 m walls (13.1 m square).
name: maze_01
generator: {type: maze, seed: 4, cols: 10, rows: 10, corridor_width: 1.2, wall_thickness: 0.1,
            resolution: 0.05, braid: 0.0, min_start_goal_distance: 9}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 200
