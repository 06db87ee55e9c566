# 10 m x 10 m room with ten rotated boxes and ten circles of 0.3 - 1.2 m.
name: random_01
generator: {type: random, seed: 2, width: 10, height: 10, resolution: 0.05, boxes: 10,
            circles: 10, min_size: 0.3, max_size: 1.2, min_start_goal_distance: 7}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 100
