# The Jackal's TD3 local policy: the design's algorithm with ppo_jackal_conv.yaml's robot,
# observation (60 min-pooled bins with their validity channel, the next two waypoints of a
# Theta* path, the last action), reward and Conv1d encoder
# (16 channels, kernel 5, stride 2; then 16, kernel 3, stride 2) in front of actor and critics.
# Worlds: BARN's training split (index % 6 != 0), generated caves, maze, office and warehouse
# layouts, and training-only scenes with pedestrians and patrols (data/scenes/train/; the crowd
# benchmark scenes are never trained on). Damage in three quarters of the episodes (half gave
# 82 % on BARN's test split with a quarter of the view dead, three quarters 86 %). 400,000 steps:
# the same run's policy at 600,000 steps was worse under damage (40 %; docs/learning.md). Four
# environments in lock step; one gradient step per two environment steps; both cores with
# --workers 2 (bit-identical for any worker count).
algorithm: td3
td3:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256]
  encoder: {channels: 2, bins: 60, stages: [{out_channels: 16, kernel: 5, stride: 2},
                                           {out_channels: 16, kernel: 3, stride: 2}]}
  gamma: 0.99
  tau: 0.005
  actor_lr: 0.0003
  critic_lr: 0.0003
  batch_size: 256
  policy_delay: 2
  target_noise: 0.2
  target_noise_clip: 0.5
  exploration_noise: 0.3
  exploration_noise_final: 0.1
  exploration_decay_steps: 600000
  buffer_size: 1000000
  warmup_steps: 20000
  train_freq: 2
  gradient_steps: 1
  gradient_chunks: 2
trainer:
  steps: 400000
  eval_every: 200000
  eval_episodes: 60
  log_every: 20000
  envs: 4
  seed: 1
env:
  type: navigation
  robot: jackal
  observation: {bins: 60, frames: 1, damaged: mask, next_waypoint: true, last_action: true,
                range_scale: 4, goal_scale: 5}
  action: {v_max: 2.0, w_max: 3.14, dt: 0.1}
  reward: {preset: progress, timeout: -5, obstacle: 0.5, obstacle_range: 0.3}
  goals: {mode: path_waypoints, spacing: 1.0, switch_radius: 0.6, tolerance: 0.3,
          clearance_margin: 0.05}
  max_steps: 300
  scene_pool: 30
  scene_seed: 11
  corruption: {probability: 0.75, specs: ["sectors:fraction=25%,k=2", "sectors:fraction=25%,k=3",
                                         "sectors:fraction=25%,k=1"]}
  stages:
    - goal_min_distance: 4.0
      goal_max_distance: 12.0
      scenes:
        - {barn: ../../../shared/data/barn, worlds: train}
        - file: ../scenes/cave_01.yaml
        - file: ../scenes/maze_01.yaml
        - file: ../scenes/office_01.yaml
        - file: ../scenes/warehouse_01.yaml
        - file: ../scenes/train/people_hall.yaml
        - file: ../scenes/train/people_office.yaml
        - file: ../scenes/train/people_warehouse.yaml
