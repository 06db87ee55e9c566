#!/usr/bin/env python3
"""Environment steps per second from Python: VecNavEnv(n) and a single NavEnv, with uniform
random actions (drawn in numpy, counted in the time) and auto-reset, on one thread; the peer of
`hybridnav env-bench`, which steps the same NavEnv in C++. Rates per wall-clock second and per
second of this process's processor time (steadier on a shared machine).

Usage: PYTHONPATH=build/python python3 scripts/python_env_bench.py [--config FILE]
           [--envs 16] [--steps 20000] [--warmup 20000] [--seed 1] [--json]

--warmup counts steps per environment (VecNavEnv(16): 16 x 20000 untimed steps): each of the
n environments keeps its own pool of layouts whose planner caches are built when an episode
first uses them, so a cold VecNavEnv(16) pays that 16 times over.
"""
import argparse
import json
import os
import time

import numpy as np

import hybridnav

HERE = os.path.dirname(os.path.abspath(__file__))


def bench_vec(config, n, steps, seed, warmup):
    env = hybridnav.VecNavEnv(n, config, seed=seed)
    rng = np.random.default_rng(seed)
    env.reset()
    for _ in range(warmup):
        env.step(rng.uniform(-1.0, 1.0, (n, 2)).astype(np.float32))
    episodes = 0
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(max(1, steps // n)):
        _, _, terminated, truncated, _ = env.step(
            rng.uniform(-1.0, 1.0, (n, 2)).astype(np.float32))
        episodes += int(np.count_nonzero(terminated | truncated))
    done = (steps // n) * n
    return done / (time.perf_counter() - t0), done / (time.process_time() - c0), episodes


def bench_single(config, steps, seed, warmup):
    env = hybridnav.NavEnv(config, seed=seed)
    rng = np.random.default_rng(seed)
    env.reset()
    t0, c0, episodes = None, None, 0
    for k in range(warmup + steps):
        if k == warmup:
            t0, c0, episodes = time.perf_counter(), time.process_time(), 0
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1.0, 1.0, 2).astype(np.float32))
        if terminated or truncated:
            env.reset()
            episodes += 1
    return steps / (time.perf_counter() - t0), steps / (time.process_time() - c0), episodes


def bench_round_robin(config, n, steps, seed, warmup):
    """n separate NavEnvs stepped in turn from Python: the memory of n environments without
    the vector -> processor-time rate."""
    envs = [hybridnav.NavEnv(config, seed=seed + 100000 * i) for i in range(n)]
    rng = np.random.default_rng(seed)
    for e in envs:
        e.reset()
    c0 = None
    for k in range(n * warmup + steps):
        if k == n * warmup:
            c0 = time.process_time()
        e = envs[k % n]
        _, _, terminated, truncated, _ = e.step(rng.uniform(-1.0, 1.0, 2).astype(np.float32))
        if terminated or truncated:
            e.reset()
    return steps / (time.process_time() - c0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", default=os.path.join(HERE, "..", "data", "configs",
                                                     "td3_clean.yaml"))
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--warmup", type=int, default=20000,
                    help="untimed steps per environment first (each environment's layouts "
                         "build their planner caches on first use)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--round-robin", action="store_true",
                    help="also step --envs separate NavEnvs in turn (processor time)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    vec, vec_cpu, vec_episodes = bench_vec(a.config, a.envs, a.steps, a.seed, a.warmup)
    single, single_cpu, single_episodes = bench_single(a.config, a.steps, a.seed, a.warmup)
    out = {"envs": a.envs, "steps": a.steps, "vec_steps_per_s": vec,
           "vec_steps_per_cpu_s": vec_cpu, "vec_episodes": vec_episodes,
           "single_steps_per_s": single, "single_steps_per_cpu_s": single_cpu,
           "single_episodes": single_episodes}
    if a.round_robin:
        out["round_robin_steps_per_cpu_s"] = bench_round_robin(a.config, a.envs, a.steps,
                                                               a.seed, a.warmup)
    if a.json:
        print(json.dumps(out))
        return
    if a.round_robin:
        print(f"{a.envs} NavEnvs in turn: {out['round_robin_steps_per_cpu_s']:.0f} per "
              "processor second")
    print(f"VecNavEnv({a.envs}): {vec:.0f} steps/s, {vec_cpu:.0f} per processor second "
          f"({vec_episodes} episodes ended)")
    print(f"NavEnv:        {single:.0f} steps/s, {single_cpu:.0f} per processor second "
          f"({single_episodes} episodes ended)")


if __name__ == "__main__":
    main()
