# The Jackal's local policy of record: ppo_jackal.yaml's run (robot, observation, reward,
# BARN training worlds and caves, damage in half of the episodes, budget, seed) with a Conv1d
# encoder over the 60 scan bins and their validity channel (16 channels, kernel 5, stride 2;
# then 16, kernel 3, stride 2) in front of each network. Chosen over the plain MLP and two
# stacked frames on BARN's training worlds and held-out episodes (docs/learning.md).
algorithm: ppo
ppo:
  actor_hidden: [256, 256]
  critic_hidden: [256, 256]
  activation: tanh
  encoder: {channels: 2, bins: 60, stages: [{out_channels: 16, kernel: 5, stride: 2},
                                           {out_channels: 16, kernel: 3, stride: 2}]}
  log_std_init: -0.5
  steps_per_env: 1024
  gamma: 0.99
  gae_lambda: 0.95
  epochs: 10
  minibatch_size: 512
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: 0.0003
  anneal_lr: true
trainer:
  steps: 2000000
  eval_every: 250000
  eval_episodes: 60
  log_every: 16384
  envs: 8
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
  scene_pool: 6
  scene_seed: 11
  corruption: {probability: 0.5, specs: ["sectors:fraction=25%,k=2", "sectors:fraction=25%,k=3",
                                         "sectors:fraction=25%,k=1"]}
  stages:
    - goal_min_distance: 4.0
      goal_max_distance: 12.0
      scenes:
        - {barn: ../../../shared/data/barn, worlds: train}
        - file: ../scenes/cave_01.yaml
