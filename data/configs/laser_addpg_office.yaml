# DDPG on the office tasks with the global path's local target (the laser-navigation study's
# ADDPG): one critic, no target smoothing, no policy delay (DDPG as a configuration of TD3),
# the waypoints of the Theta* path as targets; four environment copies in lock-step.
td3:
  actor_hidden: [128, 128]
  critic_hidden: [128, 128]
  num_critics: 1
  target_noise: 0.0
  target_noise_clip: 0.0
  policy_delay: 1
  gamma: 0.99
  tau: 0.005
  actor_lr: 0.0003
  critic_lr: 0.0003
  batch_size: 128
  gradient_chunks: 2
  exploration_noise: 0.3
  exploration_noise_final: 0.1
  exploration_decay_steps: 150000
  buffer_size: 300000
  warmup_steps: 5000
trainer:
  steps: 300000
  eval_every: 50000
  eval_episodes: 40
  log_every: 10000
  envs: 4
  workers: 2
  seed: 1
env: {file: office_tasks_env.yaml}
