"""Policies from Python: a shipped file loaded, its actions equal to the C++ actor's, and the
C++ evaluator equal to `hybridnav eval`."""
import json
import unittest

from support import CONFIG, POLICY, cli, hybridnav, reference, require_module, trace_actions

require_module()
import numpy as np  # noqa: E402


def observations(count):
    """Observations of real episodes (train and held-out) under the trace actions."""
    out = []
    for eval_split in (False, True):
        env = hybridnav.NavEnv(CONFIG, seed=3, eval=eval_split)
        while len(out) < count * (2 if eval_split else 1) // 2:
            obs, _ = env.reset()
            out.append(obs)
            for t in range(60):
                obs, _, term, trunc, _ = env.step(trace_actions(t))
                out.append(obs)
                if term or trunc:
                    break
    return np.array(out[:count], dtype=np.float32)


class PolicyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.policy = hybridnav.load_policy(POLICY)

    def test_loaded_shapes_and_metadata(self):
        p = self.policy
        self.assertEqual((p.input_dim, p.output_dim), (45, 2))
        self.assertEqual(p.spec["observation_dim"], 45)
        self.assertEqual(p.metadata["kind"], "policy")
        self.assertEqual(p.config["td3"]["actor_hidden"], [128, 128])
        action = p(np.zeros(45, dtype=np.float32))
        self.assertEqual(action.shape, (2,))
        self.assertEqual(action.dtype, np.float32)
        self.assertTrue(np.all(np.abs(action) <= 1))

    def test_actions_match_the_cpp_actor(self):
        obs = observations(300)
        text = "\n".join(" ".join(f"{x:.9g}" for x in row) for row in obs) + "\n"

        def cpp(mode):
            return np.array([[float(x) for x in line.split()]
                             for line in reference("actions", POLICY, mode, stdin=text)])

        cpp_single, cpp_batch = cpp("single"), cpp("batch")
        self.assertEqual(cpp_single.shape, (len(obs), 2))
        single = np.array([self.policy(o) for o in obs])  # one forward pass each
        np.testing.assert_allclose(single, cpp_single, rtol=0, atol=1e-6)
        batch = self.policy(obs)  # one batched forward pass, no copy of the input
        self.assertEqual(batch.shape, (len(obs), 2))
        np.testing.assert_allclose(batch, cpp_batch, rtol=0, atol=1e-6)
        # A batched product sums in another order than one column at a time (float32).
        np.testing.assert_allclose(batch, single, rtol=0, atol=2e-5)
        self.assertGreater(np.std(cpp_single[:, 0]), 0.05)  # the observations exercise it

    def test_evaluate_matches_the_command_line(self):
        env = hybridnav.NavEnv(CONFIG, eval=True)
        e = hybridnav.evaluate(self.policy, env, episodes=6)
        code, out, err = cli("eval", "--policy", POLICY, "--config", CONFIG, "--episodes", "6",
                             "--json")
        self.assertEqual(code, 0, err)
        ref = json.loads(out)
        self.assertEqual(e["episodes"], 6)
        self.assertAlmostEqual(e["success_rate"], ref["success_rate"], places=12)
        self.assertAlmostEqual(e["mean_return"], ref["mean_return"], places=6)
        self.assertAlmostEqual(e["mean_length"], ref["mean_length"], places=6)

    def test_python_loop_gives_the_evaluator_returns(self):
        env = hybridnav.NavEnv(CONFIG, eval=True)
        e = hybridnav.evaluate(self.policy, env, episodes=3, seed=hybridnav.FIRST_HELD_OUT_SEED)
        returns = []
        for k in range(3):
            obs, _ = env.reset(seed=hybridnav.FIRST_HELD_OUT_SEED + k)
            total, done = 0.0, False
            while not done:
                obs, r, term, trunc, _ = env.step(self.policy(obs))
                total += r
                done = term or trunc
            returns.append(total)
        np.testing.assert_allclose(returns, e["returns"], rtol=0, atol=1e-9)

    def test_bad_input(self):
        with self.assertRaisesRegex(ValueError, r"observations of shape \(45,\)"):
            self.policy(np.zeros(44, dtype=np.float32))
        with self.assertRaisesRegex(ValueError, "not finite"):
            self.policy(np.full(45, np.nan, dtype=np.float32))
        with self.assertRaises(hybridnav.InputError) as caught:
            hybridnav.load_policy("/nonexistent/policy.safetensors")
        code, _, err = cli("eval", "--policy", "/nonexistent/policy.safetensors", "--config",
                           CONFIG, "--episodes", "1")
        self.assertEqual(code, 2)
        self.assertEqual(err.strip(), "hybridnav eval: " + str(caught.exception))
        pendulum = hybridnav.load_policy(POLICY)
        with self.assertRaisesRegex(ValueError, "episodes must be"):
            hybridnav.evaluate(pendulum, hybridnav.NavEnv(CONFIG), episodes=0)


if __name__ == "__main__":
    unittest.main()
