# Training only: warehouse aisles (4 shelf rows x 3 blocks, 2.6 m aisles) with five
# pedestrians at 1.0 m/s and three patrols. Not a crowd benchmark scene.
name: people_warehouse
generator: {type: warehouse, seed: 103, shelf_rows: 4, shelves_per_row: 3, shelf_length: 6.0,
            shelf_depth: 1.0, aisle_width: 2.6, cross_aisle_width: 2.5, perimeter_aisle: 2.0,
            pallets: 6, resolution: 0.05, min_start_goal_distance: 12,
            pedestrians: 5, patrols: 3, agent_radius: 0.25, pedestrian_speed: 1.0,
            patrol_speed: 0.8, min_patrol_length: 3, max_patrol_length: 8}
robot: {footprint: circle, radius: 0.25, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
