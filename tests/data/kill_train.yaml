# A small, fast TD3 run on Pendulum-v1 for the kill -9 test (tests/cli/test_kill.cpp): every
# code path of the trainer (warm-up, updates, a replay ring that wraps, evaluations, log rows)
# within a few thousand steps, with a checkpoint every 250 steps.
td3:
  actor_hidden: [32, 32]
  critic_hidden: [32, 32]
  batch_size: 64
  buffer_size: 1500
  warmup_steps: 300
  train_freq: 1
  gradient_steps: 1
  exploration_noise: 0.3
  exploration_noise_final: 0.1
  exploration_decay_steps: 2000
trainer:
  steps: 4000
  eval_every: 1000
  eval_episodes: 2
  log_every: 100
  stats_window: 5
env:
  type: pendulum
