"""VecNavEnv: stacked arrays, seeds per environment, auto-reset with the final observation."""
import unittest

from support import CONFIG, hybridnav, require_module

require_module()
import numpy as np  # noqa: E402


def actions_at(t, n):
    """Deterministic actions (n, 2) at step t, different per environment."""
    i = np.arange(n)
    return np.stack([np.sin(0.3 * t + i), 0.9 * np.cos(0.17 * t + 2 * i)], 1).astype(np.float32)


class VecNavEnvTest(unittest.TestCase):
    N = 4
    SEED = 100

    @classmethod
    def setUpClass(cls):
        cls.vec = hybridnav.VecNavEnv(cls.N, CONFIG, seed=cls.SEED)
        cls.single = hybridnav.NavEnv(CONFIG, seed=0)

    def test_shapes_and_dtypes(self):
        obs, info = self.vec.reset(seed=self.SEED)
        self.assertEqual(obs.shape, (self.N, 45))
        self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(list(info["seed"]), [self.SEED + i for i in range(self.N)])
        self.assertEqual(self.vec.num_envs, self.N)
        self.assertEqual(self.vec.single_observation_space.shape, (45,))
        self.assertEqual(self.vec.observation_space.shape, (self.N, 45))
        self.assertEqual(self.vec.action_space.shape, (self.N, 2))
        obs, rewards, terminated, truncated, info = self.vec.step(actions_at(0, self.N))
        self.assertEqual(obs.shape, (self.N, 45))
        self.assertEqual(rewards.shape, (self.N,))
        self.assertEqual(rewards.dtype, np.float64)
        self.assertEqual(terminated.dtype, np.bool_)
        self.assertEqual(truncated.dtype, np.bool_)

    def test_each_environment_is_a_seeded_navenv(self):
        obs, _ = self.vec.reset(seed=7)
        for i in range(self.N):
            np.testing.assert_array_equal(obs[i], self.single.reset(seed=7 + i)[0])

    def test_auto_reset_keeps_the_final_observation(self):
        """Runs until every environment has finished an episode; each ended episode must be
        the single NavEnv's episode with that seed and those actions, and the observation
        returned in its place the first of the next seed (seed + i + n)."""
        n = self.N
        obs, _ = self.vec.reset(seed=self.SEED)
        history = [[] for _ in range(n)]  # actions of the running episode per environment
        first = [obs[i].copy() for i in range(n)]
        seeds = [self.SEED + i for i in range(n)]
        checked = set()
        for t in range(400):
            a = actions_at(t, n)
            obs, rewards, terminated, truncated, info = self.vec.step(a)
            for i in range(n):
                history[i].append(a[i])
            ended = terminated | truncated
            if not ended.any():
                self.assertNotIn("final_observation", info)
                continue
            np.testing.assert_array_equal(info["_final_observation"], ended)
            np.testing.assert_array_equal(info["_final_info"], ended)
            for i in np.flatnonzero(ended):
                final = info["final_observation"][i]
                # Replay the episode in a single environment.
                o, _ = self.single.reset(seed=seeds[i])
                np.testing.assert_array_equal(o, first[i])
                total = 0.0
                for k, act in enumerate(history[i]):
                    o, r, term, trunc, _ = self.single.step(act)
                    total += r
                    self.assertEqual(term or trunc, k == len(history[i]) - 1)
                np.testing.assert_array_equal(final, o)
                self.assertEqual(bool(term), bool(terminated[i]))
                final_info = info["final_info"][i]
                self.assertEqual(final_info["seed"], seeds[i])
                self.assertEqual(final_info["episode"]["l"], len(history[i]))
                self.assertAlmostEqual(final_info["episode"]["r"], total, places=9)
                # The next episode started at once with the next seed of this environment.
                seeds[i] += n
                np.testing.assert_array_equal(obs[i], self.single.reset(seed=seeds[i])[0])
                first[i] = obs[i].copy()
                history[i] = []
                checked.add(int(i))
            for i in np.flatnonzero(~ended):
                self.assertIsNone(info["final_observation"][i])
            if len(checked) == n:
                break
        self.assertEqual(len(checked), n, "every environment should end an episode")

    def test_threads_do_not_change_the_result(self):
        one = hybridnav.VecNavEnv(3, CONFIG, seed=5, threads=1)
        two = hybridnav.VecNavEnv(3, CONFIG, seed=5, threads=2)
        np.testing.assert_array_equal(one.reset()[0], two.reset()[0])
        for t in range(60):
            a = actions_at(t, 3)
            r1, r2 = one.step(a), two.step(a)
            for x, y in zip(r1[:4], r2[:4]):
                np.testing.assert_array_equal(x, y)

    def test_bad_input(self):
        self.vec.reset(seed=1)
        with self.assertRaisesRegex(ValueError, r"shape \(4, 2\)"):
            self.vec.step(np.zeros((3, 2), dtype=np.float32))
        bad = np.zeros((self.N, 2), dtype=np.float32)
        bad[2, 0] = np.inf
        with self.assertRaisesRegex(hybridnav.InputError, "action 4 is not finite"):
            self.vec.step(bad)
        with self.assertRaisesRegex(ValueError, r"n must be in \[1, 256\], got 0"):
            hybridnav.VecNavEnv(0, CONFIG)
        with self.assertRaisesRegex(RuntimeError, "call reset"):
            hybridnav.VecNavEnv(1, CONFIG).step(np.zeros((1, 2), dtype=np.float32))


if __name__ == "__main__":
    unittest.main()
