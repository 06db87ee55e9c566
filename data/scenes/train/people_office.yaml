# Training only: an office floor (24 m x 16 m, 1.8 m corridor) with six pedestrians at
# 0.7 m/s and two patrols in the corridor. Not a crowd benchmark scene.
name: people_office
generator: {type: office, seed: 102, width: 24, height: 16, resolution: 0.05, corridor_width: 1.8,
            min_rooms_per_side: 3, max_rooms_per_side: 5, min_room_width: 3.2, door_width: 0.9,
            min_furniture: 1, max_furniture: 3, min_start_goal_distance: 12,
            pedestrians: 6, patrols: 2, agent_radius: 0.25, pedestrian_speed: 0.7,
            patrol_speed: 1.0, min_patrol_length: 3, max_patrol_length: 8}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
