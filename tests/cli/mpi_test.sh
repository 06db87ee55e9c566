#!/usr/bin/env bash
# Rollout workers on MPI ranks give the same training run as threads: TD3 on three
# environment copies and PPO on three, under mpirun -n 2 and -n 3, byte for byte.
# Usage: mpi_test.sh HYBRIDNAV_BINARY MPIEXEC
set -uo pipefail
hn=$1
mpiexec=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
run_mpi() {  # N ARGS...
  local n=$1
  shift
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 3 ranks share 2 cores.
  "$mpiexec" --allow-run-as-root --oversubscribe -n "$n" "$hn" "$@"
}

cat >"$tmp/td3.yaml" <<'YAML'
td3: {actor_hidden: [32], critic_hidden: [32], batch_size: 32, buffer_size: 2000,
      warmup_steps: 200, gradient_chunks: 2}
trainer: {steps: 1500, eval_every: 0, eval_episodes: 2, envs: 3}
env: {type: pendulum}
YAML
cat >"$tmp/ppo.yaml" <<'YAML'
ppo: {steps_per_env: 64, epochs: 2}
trainer: {steps: 1000, eval_every: 0, eval_episodes: 2, envs: 3}
env: {type: pendulum}
YAML

for algo in td3 ppo; do
  "$hn" train --config "$tmp/$algo.yaml" --out "$tmp/$algo-threads.st" --workers 2 >/dev/null 2>&1 ||
    { echo "FAIL: $algo on threads"; fail=1; }
  for n in 2 3; do
    if ! run_mpi "$n" train --config "$tmp/$algo.yaml" --out "$tmp/$algo-mpi$n.st" --workers mpi \
      >"$tmp/out" 2>"$tmp/err"; then
      echo "FAIL: $algo under mpirun -n $n: $(cat "$tmp/err")"
      fail=1
    elif ! cmp -s "$tmp/$algo-threads.st" "$tmp/$algo-mpi$n.st"; then
      echo "FAIL: $algo under mpirun -n $n gives another policy than threads"
      fail=1
    fi
  done
done

# Without ranks to run the rollouts: one clear line, exit code 2.
"$hn" train --config "$tmp/td3.yaml" --out "$tmp/x.st" --workers mpi >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -ne 2 ] || [ "$(wc -l <"$tmp/err")" -ne 1 ]; then
  echo "FAIL: --workers mpi outside mpirun: exit $rc, $(cat "$tmp/err")"
  fail=1
fi
[ "$fail" -eq 0 ] && echo "mpi: threads and ranks agree"
exit "$fail"
