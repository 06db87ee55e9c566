# An office floor to explore, 16 m x 12 m: a corridor with two or three rooms on each side.
# The robot starts in the corridor knowing nothing of the map (the explore example).
name: explore_01
generator: {type: office, seed: 3, width: 16, height: 12, resolution: 0.05,
            min_rooms_per_side: 2, max_rooms_per_side: 3, min_furniture: 1, max_furniture: 2,
            min_start_goal_distance: 8}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 600
