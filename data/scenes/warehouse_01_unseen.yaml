# warehouse_01 with three obstacles the map does not hold, drawn per run onto the route (discs and
# boxes of 0.3-0.6 m, at most 0.3 m beside it, none within 1.5 m of start or goal).
name: warehouse_01_unseen
generator: {type: warehouse, seed: 1, shelf_rows: 5, shelves_per_row: 3, shelf_length: 7.0,
            shelf_depth: 1.0, aisle_width: 2.4, cross_aisle_width: 2.5, perimeter_aisle: 2.0,
            pallets: 8, resolution: 0.05, min_start_goal_distance: 15}
robot: {footprint: circle, radius: 0.25, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
unseen_obstacles: {count: 3, min_size: 0.3, max_size: 0.6, max_offset: 0.3, keep_out: 1.5}
