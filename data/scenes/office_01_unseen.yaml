# office_01 with three obstacles the map does not hold, drawn per run onto the route (discs and
# boxes of 0.3-0.6 m, at most 0.3 m beside it, none within 1.5 m of start or goal).
name: office_01_unseen
generator: {type: office, seed: 12, width: 20, height: 14, resolution: 0.05,
            min_start_goal_distance: 12}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 120
unseen_obstacles: {count: 3, min_size: 0.3, max_size: 0.6, max_offset: 0.3, keep_out: 1.5}
