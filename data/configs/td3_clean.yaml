# The clean-trained twin of td3_local.yaml: the same task and budget, never a damaged sensor.
# The robustness comparison of the imperfect-sensor study evaluates both on damaged scans.
td3:
  actor_hidden: [128, 128]
  critic_hidden: [128, 128]
  gamma: 0.99
  tau: 0.005
  actor_lr: 0.0003
  critic_lr: 0.0003
  batch_size: 128
  policy_delay: 2
  target_noise: 0.2
  target_noise_clip: 0.5
  exploration_noise: 0.3
  exploration_noise_final: 0.1
  exploration_decay_steps: 150000
  buffer_size: 400000
  warmup_steps: 5000
  train_freq: 1
  gradient_steps: 1
trainer:
  steps: 400000
  eval_every: 25000
  eval_episodes: 50
  log_every: 5000
  seed: 1
env:
  type: navigation
  observation: {bins: 20, frames: 1, damaged: mask, last_action: true, range_scale: 4,
                goal_scale: 5}
  action: {v_max: 0.5, w_max: 1.0, dt: 0.1}
  reward: {preset: progress, timeout: -5, obstacle: 0.5, obstacle_range: 0.5}
  goals: {mode: random_local, tolerance: 0.3, clearance_margin: 0.1}
  max_steps: 300
  scene_pool: 6
  scene_seed: 11
  corruption: {probability: 0.0, specs: ["sectors:fraction=25%,k=2", "sectors:fraction=25%,k=3",
                                         "sectors:fraction=25%,k=1"]}
  stages:
    - goal_min_distance: 1.0
      goal_max_distance: 4.0
      scenes:
        - file: ../scenes/random_01.yaml
        - file: ../scenes/office_01.yaml
        - file: ../scenes/warehouse_01.yaml
        - file: ../scenes/maze_01.yaml
