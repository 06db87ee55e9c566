# PPO on Pendulum-v1: `hybridnav train --env pendulum --algo ppo` runs exactly this.
# rl-baselines3-zoo's hyperparams/ppo.yml entry for Pendulum-v1 (4 environments x 1024 steps,
# gamma 0.9, GAE lambda 0.95, 10 epochs of minibatches of 64, lr 1e-3, clip 0.2, no entropy
# bonus; SB3's defaults otherwise: tanh 64-64 networks, orthogonal init, vf_coef 0.5,
# max_grad_norm 0.5), but a plain Gaussian policy instead of gSDE. Two changes, measured on
# seeds 11-20 (never on the reported seeds 1-3): the step size decays linearly to 0, and the
# initial std is 1 action unit (2 N m).
ppo:
  actor_hidden: [64, 64]
  critic_hidden: [64, 64]
  activation: tanh
  log_std_init: 0.0
  steps_per_env: 1024
  gamma: 0.9
  gae_lambda: 0.95
  epochs: 10
  minibatch_size: 64
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  learning_rate: 0.001
  anneal_lr: true
trainer:
  steps: 100000
  eval_every: 20000
  eval_episodes: 50
  log_every: 4096
  envs: 4
  seed: 1
env:
  type: pendulum
