#!/usr/bin/env python3
"""TD3 gradient updates per second in PyTorch, the peer of `hybridnav td3-bench`.

Same work per update as Td3Agent::update (Fujimoto et al. 2018, TD3.train()): sample a minibatch
from a replay buffer of random transitions; target actions from the target actor with clipped
Gaussian smoothing noise; clipped double-Q target from the two target critics; one MSE step per
critic, each with its own Adam; every second update an actor step on -Q1(s, pi(s)) and Polyak
averaging (tau 0.005) of all targets. Actor obs-hidden-action (ReLU, tanh output), critics
(obs+action)-hidden-1 (ReLU), float32, one thread.

By default the actor step takes gradients for the actor's parameters only
(torch.autograd.grad), as Td3Agent does; --plain-backward uses loss.backward() as the reference
implementations do, which also computes unused critic weight gradients.

Usage: /usr/bin/python3 bench/torch/td3_update_bench.py [--hidden 800,600] [--batch 40 256]
           [--obs 24] [--action 2] [--seconds 3] [--plain-backward] [--default-malloc] [--json]
"""
import argparse
import copy
import json
import os
import sys
import time

# One BLAS thread: Debian's torch calls the system BLAS (OpenBLAS when libopenblas0-pthread is
# installed), whose thread count is read from the environment when it loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

# PyTorch allocates its activations and gradients anew at every step. With glibc's defaults every
# buffer over 128 KiB is a fresh mmap, zero-filled page by page and unmapped when freed, which
# costs more than the arithmetic at these sizes (about 3x at 24-800-600-2, batch 40). A tuned
# PyTorch setup avoids that (jemalloc, tcmalloc, or these glibc settings), so the script re-runs
# itself with them unless --default-malloc is given or GLIBC_TUNABLES is already set.
TUNED_MALLOC = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=4294967296"
if "--default-malloc" not in sys.argv and "GLIBC_TUNABLES" not in os.environ:
    os.environ["GLIBC_TUNABLES"] = TUNED_MALLOC
    os.execv(sys.executable, [sys.executable] + sys.argv)

import torch  # noqa: E402
from torch import nn  # noqa: E402


def mlp(inputs, hidden, outputs, output_activation=None):
    layers, width = [], inputs
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    layers.append(nn.Linear(width, outputs))
    if output_activation is not None:
        layers.append(output_activation)
    return nn.Sequential(*layers)


class Td3:
    def __init__(self, obs, act, hidden, plain_backward, gamma=0.99, tau=0.005, delay=2,
                 noise=0.2, noise_clip=0.5, lr=1e-3):
        self.actor = mlp(obs, hidden, act, nn.Tanh())
        self.critics = [mlp(obs + act, hidden, 1), mlp(obs + act, hidden, 1)]
        self.actor_target = copy.deepcopy(self.actor)
        self.critic_targets = [copy.deepcopy(c) for c in self.critics]
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=lr)
        self.critic_opts = [torch.optim.Adam(c.parameters(), lr=lr) for c in self.critics]
        self.params = list(self.actor.parameters()) + [p for c in self.critics for p in c.parameters()]
        self.targets = (list(self.actor_target.parameters())
                        + [p for c in self.critic_targets for p in c.parameters()])
        self.actor_params = list(self.actor.parameters())
        self.gamma, self.tau, self.delay = gamma, tau, delay
        self.noise, self.noise_clip = noise, noise_clip
        self.plain_backward = plain_backward
        self.updates = 0

    def update(self, obs, action, reward, next_obs, terminated):
        self.updates += 1
        with torch.no_grad():
            smoothing = (torch.randn_like(action) * self.noise).clamp(-self.noise_clip,
                                                                      self.noise_clip)
            next_action = (self.actor_target(next_obs) + smoothing).clamp(-1.0, 1.0)
            next_sa = torch.cat([next_obs, next_action], 1)
            next_q = torch.min(self.critic_targets[0](next_sa), self.critic_targets[1](next_sa))
            y = reward + self.gamma * (1.0 - terminated) * next_q
        sa = torch.cat([obs, action], 1)
        for critic, opt in zip(self.critics, self.critic_opts):
            loss = nn.functional.mse_loss(critic(sa), y)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        if self.updates % self.delay == 0:
            actor_loss = -self.critics[0](torch.cat([obs, self.actor(obs)], 1)).mean()
            self.actor_opt.zero_grad(set_to_none=True)
            if self.plain_backward:
                actor_loss.backward()
            else:
                grads = torch.autograd.grad(actor_loss, self.actor_params)
                for p, g in zip(self.actor_params, grads):
                    p.grad = g
            self.actor_opt.step()
            with torch.no_grad():
                torch._foreach_mul_(self.targets, 1.0 - self.tau)
                torch._foreach_add_(self.targets, self.params, alpha=self.tau)


def bench(obs_dim, act_dim, hidden, batch, seconds, plain_backward, seed=0):
    torch.manual_seed(seed)
    agent = Td3(obs_dim, act_dim, hidden, plain_backward)
    n = 10_000
    buffer = {
        "obs": torch.randn(n, obs_dim),
        "action": torch.rand(n, act_dim) * 2 - 1,
        "reward": torch.randn(n, 1),
        "next_obs": torch.randn(n, obs_dim),
        "terminated": (torch.rand(n, 1) < 0.01).float(),
    }

    def step():
        idx = torch.randint(0, n, (batch,))
        agent.update(buffer["obs"][idx], buffer["action"][idx], buffer["reward"][idx],
                     buffer["next_obs"][idx], buffer["terminated"][idx])

    for _ in range(20):
        step()
    updates, start = 0, time.perf_counter()
    while True:
        for _ in range(4):
            step()
        updates += 4
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return updates / elapsed, updates, elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hidden", default="800,600", help="hidden widths, e.g. 400,300")
    parser.add_argument("--batch", type=int, nargs="+", default=[40, 256])
    parser.add_argument("--obs", type=int, default=24)
    parser.add_argument("--action", type=int, default=2)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--plain-backward", action="store_true",
                        help="actor step with loss.backward() (also critic weight gradients)")
    parser.add_argument("--default-malloc", action="store_true",
                        help="keep glibc's default allocator settings (mmap per large buffer)")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    args = parser.parse_args()
    torch.set_num_threads(1)
    hidden = [int(h) for h in args.hidden.split(",")]
    arch = "-".join(str(x) for x in [args.obs, *hidden, args.action])
    for batch in args.batch:
        rate, updates, elapsed = bench(args.obs, args.action, hidden, batch, args.seconds,
                                       args.plain_backward)
        if args.json:
            print(json.dumps({"obs": args.obs, "hidden": hidden, "action": args.action,
                              "batch": batch, "updates_per_s": rate, "updates": updates,
                              "seconds": elapsed, "torch": torch.__version__,
                              "threads": torch.get_num_threads(),
                              "plain_backward": args.plain_backward,
                              "glibc_tunables": os.environ.get("GLIBC_TUNABLES", "")}))
        else:
            print(f"torch {torch.__version__}, {torch.get_num_threads()} thread, actor {arch}, "
                  f"twin critics, batch {batch}: {rate:.0f} updates/s")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
