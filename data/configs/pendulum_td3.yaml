description: >
  TD3 on Pendulum-v1 with the RL Zoo hyperparameters (rl-baselines3-zoo hyperparams/td3.yml),
  the reference run for checking TD3 against published results (RL Zoo: -196 +/- 119 after 20k
  steps). Same settings as `hybridnav train --env pendulum`.

td3:
  actor_hidden: [400, 300]
  critic_hidden: [400, 300]
  gamma: 0.98
  tau: 0.005
  actor_lr: 1.0e-3
  critic_lr: 1.0e-3
  batch_size: 256
  policy_delay: 2
  target_noise: 0.2
  target_noise_clip: 0.5
  exploration_noise: 0.1
  exploration_noise_final: 0.1
  buffer_size: 200000
  warmup_steps: 10000        # SB3 learning_starts
  train_freq: 200            # train_freq: one episode ...
  gradient_steps: 200        # ... with as many updates as it had steps

trainer:
  steps: 20000
  eval_every: 5000
  eval_episodes: 10
  log_every: 1000

env:
  type: pendulum
