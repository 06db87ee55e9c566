# The laser-navigation study's office: four start/target situations in data/scenes/office_01
# (20 m x 14 m, rooms on both sides of a corridor). Each task starts in a room (or the
# corridor) and ends in a room on the other side; starts vary by up to 0.3 m and 0.5 rad.
# hard_start: near the corridor wall, facing away from the target (the study's hard mode).
# Configs use it as `env: {file: office_tasks_env.yaml, ...}` and change what they need.
env:
  type: navigation
  observation: {bins: 20, frames: 1, damaged: mask, last_action: true, range_scale: 4,
                goal_scale: 5}
  action: {v_max: 0.5, w_max: 1.0, dt: 0.1}
  reward: {preset: progress, timeout: -5, obstacle: 0.5, obstacle_range: 0.5}
  goals:
    mode: tasks
    local_target: path
    spacing: 1.0
    switch_radius: 0.6
    tolerance: 0.3
    clearance_margin: 0.1
    start_jitter: 0.3
    yaw_jitter: 0.5
    tasks:
      - {name: room-to-room, start: [2.0, 11.0, 0.0], goal: [13.5, 2.0],
         hard_start: [3.0, 8.6, 1.5708]}
      - {name: diagonal, start: [2.5, 3.0, 1.5708], goal: [18.0, 11.5],
         hard_start: [2.0, 5.4, -1.5708]}
      - {name: corridor-to-room, start: [1.0, 7.0, 0.0], goal: [13.5, 11.5],
         hard_start: [0.6, 7.0, 3.1416]}
      - {name: across-the-corridor, start: [7.5, 2.0, 1.5708], goal: [7.0, 12.0],
         hard_start: [7.5, 5.4, -1.5708]}
  max_steps: 600
  stages:
    - scenes:
        - file: ../scenes/office_01.yaml
