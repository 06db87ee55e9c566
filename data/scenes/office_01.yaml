# Office floor, 20 m x 14 m: a corridor with rooms on both sides, doors and furniture.
# Start and goal lie in different rooms, about 20 m apart along the corridor.
name: office_01
generator: {type: office, seed: 12, width: 20, height: 14, resolution: 0.05,
            min_start_goal_distance: 12}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 120
