# Asynchronous PPO on the warehouse tasks (the transfer experiment of the laser-navigation
# study): the office settings on the warehouse; trained from scratch or from the office
# policy with train --init.
algorithm: appo
ppo:
  actor_hidden: [128, 128]
  critic_hidden: [128, 128]
  activation: tanh
  steps_per_env: 512
  gamma: 0.99
  gae_lambda: 0.95
  epochs: 10
  minibatch_size: 256
  clip_range: 0.2
  learning_rate: 0.0003
  anneal_lr: true
appo: {min_segments: 0}
trainer:
  steps: 400000
  eval_every: 100000
  eval_episodes: 40
  log_every: 20480
  envs: 4
  seed: 1
env: {file: warehouse_tasks_env.yaml}
