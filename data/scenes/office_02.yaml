# A larger office, 24 m x 16 m, with more and smaller rooms, more furniture and narrower
# doors (0.8 m for a 0.2 m robot).
name: office_02
generator: {type: office, seed: 5, width: 24, height: 16, resolution: 0.05, corridor_width: 1.8,
            min_rooms_per_side: 3, max_rooms_per_side: 5, min_room_width: 3.2, door_width: 0.8,
            min_furniture: 2, max_furniture: 4, min_start_goal_distance: 14}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
