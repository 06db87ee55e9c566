#!/usr/bin/env python3
"""Trains a TD3 local policy in PyTorch on hybridnav.VecNavEnv and evaluates it in C++.

The task is data/configs/td3_clean.yaml (the clean-trained shipped policy's): random local goals
1-4 m away in four generated scenes, 20 LiDAR bins with a validity channel, polar goal, last
action. The networks are those of bench/torch/td3_update_bench.py (Fujimoto et al. 2018, with
the config's sizes 128-128), the hyperparameters the config's td3: block. Every --eval-every
steps the actor is written as a hybridnav policy file (safetensors: the actor's state_dict under
"actor.", the architecture, the env's spec and this config in __metadata__), read back with
hybridnav.load_policy and evaluated by the C++ evaluator on the held-out environment (the seeds
and layouts `hybridnav eval` uses). The final file works with

    hybridnav eval --policy OUT --config data/configs/td3_clean.yaml
    hybridnav navigate --scene data/scenes/office_01.yaml --policy OUT

Needs PyTorch (Debian: python3-torch), which hybridnav itself does not need: it is not in
scripts/install-deps.sh.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/train_td3.py --out POLICY
           [--minutes 15] [--steps 400000] [--envs 8] [--seed 1] [--eval-every 25000]
"""
import argparse
import copy
import json
import os
import struct
import sys
import time

# One thread for torch and BLAS (the environment steps on the same core), and glibc malloc
# settings that keep PyTorch's per-step buffers from being mapped and unmapped each time (see
# bench/torch/td3_update_bench.py).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
if "GLIBC_TUNABLES" not in os.environ:
    os.environ["GLIBC_TUNABLES"] = ("glibc.malloc.mmap_threshold=33554432:"
                                    "glibc.malloc.trim_threshold=4294967296")
    os.execv(sys.executable, [sys.executable] + sys.argv)

import numpy as np  # noqa: E402
import torch  # noqa: E402
from torch import nn  # noqa: E402

import hybridnav  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "..", "data", "configs", "td3_clean.yaml")

# The td3: block of td3_clean.yaml.
TD3 = dict(actor_hidden=[128, 128], critic_hidden=[128, 128], gamma=0.99, tau=0.005,
           actor_lr=3e-4, critic_lr=3e-4, batch_size=128, policy_delay=2, target_noise=0.2,
           target_noise_clip=0.5, exploration_noise=0.3, exploration_noise_final=0.1,
           exploration_decay_steps=150000, buffer_size=400000, warmup_steps=5000)


def mlp(inputs, hidden, outputs, output_activation=None):
    """bench/torch's network: Linear-ReLU blocks, then Linear (and the output activation)."""
    layers, width = [], inputs
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    layers.append(nn.Linear(width, outputs))
    if output_activation is not None:
        layers.append(output_activation)
    return nn.Sequential(*layers)


class Td3:
    """TD3 (Fujimoto et al. 2018): twin critics each with its own Adam, clipped target
    smoothing, delayed actor steps and Polyak averaging."""

    def __init__(self, obs_dim, act_dim, c):
        self.c = c
        self.actor = mlp(obs_dim, c["actor_hidden"], act_dim, nn.Tanh())
        self.critics = [mlp(obs_dim + act_dim, c["critic_hidden"], 1) for _ in range(2)]
        self.actor_target = copy.deepcopy(self.actor)
        self.critic_targets = [copy.deepcopy(q) for q in self.critics]
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=c["actor_lr"])
        self.critic_opts = [torch.optim.Adam(q.parameters(), lr=c["critic_lr"])
                            for q in self.critics]
        self.params = list(self.actor.parameters()) + [p for q in self.critics
                                                       for p in q.parameters()]
        self.targets = list(self.actor_target.parameters()) + [p for q in self.critic_targets
                                                               for p in q.parameters()]
        self.updates = 0

    def update(self, obs, action, reward, next_obs, terminated):
        c = self.c
        self.updates += 1
        with torch.no_grad():
            noise = (torch.randn_like(action) * c["target_noise"]).clamp(
                -c["target_noise_clip"], c["target_noise_clip"])
            next_action = (self.actor_target(next_obs) + noise).clamp(-1.0, 1.0)
            next_sa = torch.cat([next_obs, next_action], 1)
            next_q = torch.min(self.critic_targets[0](next_sa), self.critic_targets[1](next_sa))
            y = reward + c["gamma"] * (1.0 - terminated) * next_q
        sa = torch.cat([obs, action], 1)
        for critic, opt in zip(self.critics, self.critic_opts):
            loss = nn.functional.mse_loss(critic(sa), y)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        if self.updates % c["policy_delay"] == 0:
            actor_loss = -self.critics[0](torch.cat([obs, self.actor(obs)], 1)).mean()
            self.actor_opt.zero_grad(set_to_none=True)
            grads = torch.autograd.grad(actor_loss, list(self.actor.parameters()))
            for p, g in zip(self.actor.parameters(), grads):
                p.grad = g
            self.actor_opt.step()
            with torch.no_grad():
                torch._foreach_mul_(self.targets, 1.0 - c["tau"])
                torch._foreach_add_(self.targets, self.params, alpha=c["tau"])


class Replay:
    """Preallocated arrays with a ring index; terminated only (a time limit is not terminal)."""

    def __init__(self, size, obs_dim, act_dim):
        self.obs = np.zeros((size, obs_dim), np.float32)
        self.next_obs = np.zeros((size, obs_dim), np.float32)
        self.action = np.zeros((size, act_dim), np.float32)
        self.reward = np.zeros((size, 1), np.float32)
        self.terminated = np.zeros((size, 1), np.float32)
        self.size, self.at, self.full = size, 0, False

    def add(self, obs, action, reward, next_obs, terminated):
        n = len(obs)
        idx = (self.at + np.arange(n)) % self.size
        self.obs[idx], self.action[idx], self.next_obs[idx] = obs, action, next_obs
        self.reward[idx, 0], self.terminated[idx, 0] = reward, terminated
        self.full = self.full or self.at + n >= self.size
        self.at = (self.at + n) % self.size

    def sample(self, rng, batch):
        idx = rng.integers(0, self.size if self.full else self.at, batch)
        return tuple(torch.from_numpy(a[idx]) for a in
                     (self.obs, self.action, self.reward, self.next_obs, self.terminated))


def save_policy(path, actor, obs_dim, spec_json, config):
    """Writes the actor as a hybridnav policy file, atomically (temp file + rename)."""
    layers = []
    for m in actor:
        if isinstance(m, nn.Linear):
            layers.append({"type": "Linear", "out_features": m.out_features})
        else:
            layers.append({"type": type(m).__name__})  # ReLU, Tanh
    header, blobs, offset = {}, [], 0
    for name, t in actor.state_dict().items():
        data = t.detach().to(torch.float32).contiguous().numpy().astype("<f4").tobytes()
        header["actor." + name] = {"dtype": "F32", "shape": list(t.shape),
                                   "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    header["__metadata__"] = {
        "format": "pt", "kind": "policy",
        "architecture": json.dumps({"input_dim": obs_dim, "layers": layers}),
        "spec": spec_json, "config": json.dumps(config),
    }
    text = json.dumps(header).encode()
    text += b" " * (-len(text) % 8)
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text + b"".join(blobs))
    os.replace(tmp, path)


def evaluate(path, episodes):
    """The C++ evaluator on the held-out environment, as `hybridnav eval` runs it."""
    env = hybridnav.NavEnv(CONFIG, eval=True)
    return hybridnav.evaluate(hybridnav.load_policy(path), env, episodes=episodes)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="policy file to write (safetensors)")
    ap.add_argument("--minutes", type=float, default=15.0, help="wall-clock budget")
    ap.add_argument("--steps", type=int, default=400000, help="environment steps at most")
    ap.add_argument("--envs", type=int, default=8, help="environments of the VecNavEnv")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--eval-every", type=int, default=25000)
    ap.add_argument("--eval-episodes", type=int, default=50)
    args = ap.parse_args()
    start = time.monotonic()
    budget = 60.0 * args.minutes
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    rng = np.random.default_rng(args.seed)
    c = TD3
    env = hybridnav.VecNavEnv(args.envs, CONFIG, seed=args.seed * 1000003)
    n, obs_dim = env.num_envs, env.observation_dim
    agent = Td3(obs_dim, 2, c)
    replay = Replay(c["buffer_size"], obs_dim, 2)
    config = {"td3": c, "trainer": {"steps": args.steps, "envs": n, "seed": args.seed},
              "trained_by": "examples/python/train_td3.py"}
    obs, _ = env.reset()
    steps, episodes, next_eval = 0, 0, args.eval_every
    recent = []  # (return, success) of the last 100 training episodes
    print(f"TD3 on VecNavEnv({n}) for {args.minutes} min or {args.steps} steps", flush=True)
    while steps < args.steps and time.monotonic() - start < budget:
        if steps < c["warmup_steps"]:
            action = rng.uniform(-1.0, 1.0, (n, 2)).astype(np.float32)
        else:
            frac = min(1.0, steps / c["exploration_decay_steps"])
            sigma = c["exploration_noise"] + frac * (c["exploration_noise_final"]
                                                     - c["exploration_noise"])
            with torch.no_grad():
                action = agent.actor(torch.from_numpy(obs)).numpy()
            action = np.clip(action + rng.normal(0.0, sigma, action.shape), -1, 1)
            action = action.astype(np.float32)
        next_obs, reward, terminated, truncated, info = env.step(action)
        stored_next = next_obs.copy()
        if "final_observation" in info:
            for i in np.flatnonzero(info["_final_observation"]):
                stored_next[i] = info["final_observation"][i]
                fi = info["final_info"][i]
                recent = (recent + [(fi["episode"]["r"], fi["success"])])[-100:]
                episodes += 1
        replay.add(obs, action, reward, stored_next, terminated.astype(np.float32))
        obs = next_obs
        steps += n
        if steps >= c["warmup_steps"]:
            for _ in range(n):  # one gradient step per environment step
                agent.update(*replay.sample(rng, c["batch_size"]))
        if steps >= next_eval:
            next_eval += args.eval_every
            save_policy(args.out, agent.actor, obs_dim, env.spec_json, config)
            e = evaluate(args.out, args.eval_episodes)
            train = np.mean([r for r, _ in recent]) if recent else float("nan")
            ok = np.mean([s for _, s in recent]) if recent else float("nan")
            print(f"{steps} steps, {episodes} episodes, {time.monotonic() - start:.0f} s: "
                  f"train return {train:.2f} success {ok:.2f} | held-out success "
                  f"{e['success_rate']:.2f} return {e['mean_return']:.2f}", flush=True)
    save_policy(args.out, agent.actor, obs_dim, env.spec_json, config)
    e = evaluate(args.out, 100)
    print(f"final: {steps} steps, {agent.updates} updates in {time.monotonic() - start:.0f} s; "
          f"held-out (100 episodes from seed {hybridnav.FIRST_HELD_OUT_SEED}): success "
          f"{e['success_rate']:.2f}, collision {e['collision_rate']:.2f}, timeout "
          f"{e['timeout_rate']:.2f}, return {e['mean_return']:.2f}", flush=True)
    print(f"policy: {args.out}")


if __name__ == "__main__":
    main()
