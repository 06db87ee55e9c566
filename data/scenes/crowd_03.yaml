# The office floor of office_01 with ten pedestrians and two patrols in its rooms and corridor:
# people in doors and a corridor 2 m wide.
name: crowd_03
generator: {type: office, seed: 12, width: 20, height: 14, resolution: 0.05,
            min_start_goal_distance: 12, pedestrians: 10, patrols: 2, agent_radius: 0.25,
            pedestrian_speed: 1.0, patrol_speed: 0.8, min_patrol_length: 3, max_patrol_length: 8}
robot: {footprint: circle, radius: 0.2, v_max: 0.5, v_min: 0, w_max: 1.0, a_max: 1.0, alpha_max: 2.0}
lidar: {beams: 360, fov_deg: 360, min_range: 0.1, max_range: 10.0}
goal_tolerance: 0.3
time_limit: 150
