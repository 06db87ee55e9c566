# The laser-navigation study's warehouse: four tasks of its own in data/scenes/warehouse_01
# (30.4 m x 19 m, five shelf rows of three blocks, pallets): corner to corner, aisle to
# aisle across the cross aisles, and around the pallets. The transfer experiment trains here
# from the office policy (--init) and from scratch.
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
      - {name: corner-to-corner, start: [1.2, 1.2, 0.0], goal: [27.0, 17.8],
         hard_start: [1.2, 1.2, 3.1416]}
      - {name: aisle-to-aisle, start: [3.0, 11.2, 0.0], goal: [25.0, 4.4],
         hard_start: [2.6, 10.5, 3.1416]}
      - {name: past-the-pallets, start: [15.0, 14.1, 3.1416], goal: [5.5, 8.2],
         hard_start: [15.0, 14.6, 0.0]}
      - {name: perimeter, start: [29.4, 9.5, -1.5708], goal: [14.0, 1.0],
         hard_start: [29.4, 9.5, 1.5708]}
  max_steps: 1000
  stages:
    - scenes:
        - file: ../scenes/warehouse_01.yaml
