# Training only: a 16 m x 12 m hall with crates, eight pedestrians at 1.3 m/s and three
# patrols. Not one of the crowd benchmark scenes (crowd_01..03): other size, clutter, counts
# and speeds, and the training pool draws its own layouts from it.
name: people_hall
generator: {type: random, seed: 101, width: 16, height: 12, resolution: 0.05, boxes: 6,
            circles: 4, min_size: 0.3, max_size: 0.9, min_start_goal_distance: 10,
            pedestrians: 8, patrols: 3, agent_radius: 0.25, pedestrian_speed: 1.3,
            patrol_speed: 0.6, min_patrol_length: 3, max_patrol_length: 9}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 120
