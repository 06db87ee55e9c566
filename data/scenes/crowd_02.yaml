# A larger hall, 24 m x 16 m, with more columns and crates; twelve pedestrians walking between
# random goals and two patrols. Start and goal lie at least 16 m apart.
name: crowd_02
generator: {type: random, seed: 21, width: 24, height: 16, resolution: 0.05, boxes: 6,
            circles: 8, min_size: 0.4, max_size: 1.0, min_start_goal_distance: 16,
            pedestrians: 12, patrols: 2, agent_radius: 0.25, pedestrian_speed: 1.0,
            patrol_speed: 0.8, min_patrol_length: 4, max_patrol_length: 10}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
