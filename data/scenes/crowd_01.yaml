# An open hall, 20 m x 14 m, with a few columns and crates, ten pedestrians walking between
# random goals and two patrols going back and forth on straight routes.
name: crowd_01
generator: {type: random, seed: 3, width: 20, height: 14, resolution: 0.05, boxes: 4,
            circles: 6, min_size: 0.4, max_size: 1.0, min_start_goal_distance: 14,
            pedestrians: 10, patrols: 2, agent_radius: 0.25, pedestrian_speed: 1.0,
            patrol_speed: 0.8, min_patrol_length: 4, max_patrol_length: 10}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 120
