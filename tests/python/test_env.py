"""NavEnv from Python: the Gymnasium API, shapes and dtypes, and the same episodes as C++."""
import json
import os
import tempfile
import unittest

from support import CONFIG, SOURCE_DIR, cli, hybridnav, reference, require_module, trace_actions

require_module()
import numpy as np  # noqa: E402


def cpp_trace(seed, steps, split="train"):
    """(rewards, terminated, truncated, observations) of the C++ environment under the trace
    actions, from nav_env_reference (loadTrainingConfig + makeEnvironment)."""
    rows = [line.split() for line in reference("trace", CONFIG, str(seed), str(steps), split)]
    rewards = np.array([float(r[0]) for r in rows[1:]])
    terminated = [r[1] == "1" for r in rows[1:]]
    truncated = [r[2] == "1" for r in rows[1:]]
    obs = np.array([[float(x) for x in r[3:]] for r in rows], dtype=np.float32)
    return rewards, terminated, truncated, obs


def py_trace(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    observations, rewards, terminated, truncated = [obs], [], [], []
    for t in range(steps):
        obs, r, term, trunc, _ = env.step(trace_actions(t))
        observations.append(obs)
        rewards.append(r)
        terminated.append(term)
        truncated.append(trunc)
        if term or trunc:
            break
    return np.array(rewards), terminated, truncated, np.array(observations)


class NavEnvApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.env = hybridnav.NavEnv(CONFIG, seed=3)

    def test_spaces_describe_the_observation(self):
        space = self.env.observation_space
        self.assertEqual(space.shape, (45,))  # 20 bins x 2 (mask) + goal 3 + last action 2
        self.assertEqual(space.dtype, np.float32)
        self.assertTrue(np.all(space.low[:40] == 0) and np.all(space.high[:40] == 1))
        self.assertEqual(space.low[40], 0.0)
        self.assertEqual(space.high[40], np.inf)  # distance to the goal / goal_scale
        self.assertTrue(np.all(space.low[41:] == -1) and np.all(space.high[41:] == 1))
        self.assertEqual(self.env.action_space.shape, (2,))
        self.assertTrue(np.all(self.env.action_space.low == -1))
        self.assertTrue(np.all(self.env.action_space.high == 1))

    def test_reset_and_step_types(self):
        obs, info = self.env.reset(seed=5)
        self.assertEqual(obs.shape, (45,))
        self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(info["seed"], 5)
        self.assertTrue(self.env.observation_space.contains(obs))
        obs, reward, terminated, truncated, info = self.env.step(np.array([0.2, 0.1]))
        self.assertEqual(obs.dtype, np.float32)
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)
        self.assertIn("success", info)
        self.assertTrue(self.env.observation_space.contains(obs))
        # The last action closes the observation, clamped to [-1, 1].
        np.testing.assert_array_equal(obs[-2:], np.array([0.2, 0.1], dtype=np.float32))

    def test_reset_without_seed_takes_the_next_seed(self):
        env = hybridnav.NavEnv(CONFIG, seed=10)
        self.assertEqual(env.reset()[1]["seed"], 10)
        self.assertEqual(env.reset()[1]["seed"], 11)
        self.assertEqual(env.reset(seed=40)[1]["seed"], 40)
        self.assertEqual(env.reset()[1]["seed"], 41)

    def test_same_seed_same_episode(self):
        a = py_trace(self.env, 8, 40)
        b = py_trace(hybridnav.NavEnv(CONFIG, seed=0), 8, 40)
        np.testing.assert_array_equal(a[3], b[3])
        np.testing.assert_array_equal(a[0], b[0])

    def test_dict_config_gives_the_file_config(self):
        env_block = {
            "type": "navigation",
            "observation": {"bins": 20, "frames": 1, "damaged": "mask", "last_action": True,
                            "range_scale": 4, "goal_scale": 5},
            "action": {"v_max": 0.5, "w_max": 1.0, "dt": 0.1},
            "reward": {"preset": "progress", "timeout": -5, "obstacle": 0.5,
                       "obstacle_range": 0.5},
            "goals": {"mode": "random_local", "tolerance": 0.3, "clearance_margin": 0.1},
            "max_steps": 300, "scene_pool": 6, "scene_seed": 11,
            "stages": [{"goal_min_distance": 1.0, "goal_max_distance": 4.0,
                        "scenes": [{"file": "../scenes/random_01.yaml"},
                                   {"file": "../scenes/office_01.yaml"},
                                   {"file": "../scenes/warehouse_01.yaml"},
                                   {"file": "../scenes/maze_01.yaml"}]}],
        }
        base = os.path.join(SOURCE_DIR, "data", "configs")
        env = hybridnav.NavEnv(env_block, seed=0, base_dir=base)
        for seed in (2, 9):
            np.testing.assert_array_equal(py_trace(env, seed, 30)[3],
                                          py_trace(self.env, seed, 30)[3])


class NavEnvMatchesCpp(unittest.TestCase):
    """Against nav_env_reference: the config loaded and the environment built by the library
    as `hybridnav train` / `hybridnav eval` do, stepped with the same actions."""

    def check(self, split, seeds):
        env = hybridnav.NavEnv(CONFIG, seed=0, eval=split == "eval")
        for seed in seeds:
            rewards, term, trunc, obs = cpp_trace(seed, 120, split)
            py_rewards, py_term, py_trunc, py_obs = py_trace(env, seed, 120)
            self.assertEqual(py_obs.shape, obs.shape)
            np.testing.assert_array_equal(py_obs, obs)  # float32 printed with 9 digits
            np.testing.assert_allclose(py_rewards, rewards, rtol=0, atol=1e-12)
            self.assertEqual(py_term, term)
            self.assertEqual(py_trunc, trunc)

    def test_training_episodes(self):
        self.check("train", [1, 2, 77])

    def test_held_out_episodes(self):
        self.check("eval", [hybridnav.FIRST_HELD_OUT_SEED, hybridnav.FIRST_HELD_OUT_SEED + 5])

    def test_held_out_copy_draws_other_layouts(self):
        train = hybridnav.NavEnv(CONFIG, seed=0)
        held = hybridnav.NavEnv(CONFIG, seed=0, eval=True)
        self.assertTrue(held.held_out)
        self.assertFalse(np.array_equal(train.reset(seed=4)[0], held.reset(seed=4)[0]))


class NavEnvBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.env = hybridnav.NavEnv(CONFIG, seed=0)

    def test_bad_actions_raise_value_error(self):
        self.env.reset(seed=1)
        with self.assertRaisesRegex(ValueError, r"shape \(2,\)"):
            self.env.step(np.zeros(3, dtype=np.float32))
        with self.assertRaisesRegex(hybridnav.InputError, "action 1 is not finite"):
            self.env.step([0.0, float("nan")])

    def test_step_before_reset_and_after_the_end(self):
        env = hybridnav.NavEnv(CONFIG, seed=0)
        with self.assertRaisesRegex(RuntimeError, "call reset"):
            env.step([0.0, 0.0])
        with self.assertRaisesRegex(RuntimeError, "call reset"):
            env.pose
        env.reset(seed=1)
        done = False
        while not done:
            _, _, terminated, truncated, _ = env.step([1.0, 0.0])
            done = terminated or truncated
        with self.assertRaisesRegex(RuntimeError, "call reset"):
            env.step([0.0, 0.0])

    def test_unknown_option(self):
        with self.assertRaisesRegex(ValueError, "unknown option 'speed'"):
            self.env.reset(seed=1, options={"speed": 2})

    def test_missing_file_and_not_a_config(self):
        with self.assertRaises(ValueError):
            hybridnav.NavEnv("/nonexistent/config.yaml")
        with self.assertRaisesRegex(ValueError, "config must be"):
            hybridnav.NavEnv(42)
        with self.assertRaisesRegex(ValueError, "needs a navigation environment, got 'pendulum'"):
            hybridnav.NavEnv({"type": "pendulum"})

    def test_message_is_the_command_lines(self):
        # The same bad config through `hybridnav eval` (exit code 2, one line on stderr) and
        # through NavEnv: the message after "hybridnav eval: " is the exception's.
        with open(CONFIG) as f:
            text = f.read().replace("max_steps: 300", "max_steps: -4")
        text = text.replace("../scenes/", os.path.join(SOURCE_DIR, "data", "scenes") + "/")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "bad.yaml")
            with open(path, "w") as f:
                f.write(text)
            with self.assertRaises(ValueError) as caught:
                hybridnav.NavEnv(path)
            code, _, err = cli("eval", "--policy", "data/policies/td3_clean.safetensors",
                               "--config", path, "--episodes", "1")
        self.assertEqual(code, 2)
        self.assertEqual(err.count("\n"), 1)
        self.assertIn("max_steps", str(caught.exception))
        self.assertEqual(err.strip(), "hybridnav eval: " + str(caught.exception))


class GymnasiumRegistration(unittest.TestCase):
    def test_registered_when_gymnasium_is_installed(self):
        try:
            import gymnasium
        except ImportError:
            self.skipTest("gymnasium not installed (optional)")
        env = gymnasium.make("hybridnav/Nav-v0", config=CONFIG, seed=1)
        obs, _ = env.reset(seed=1)
        self.assertIsInstance(env.observation_space, gymnasium.spaces.Box)
        self.assertEqual(obs.shape, env.observation_space.shape)

    def test_spec_json_is_the_policy_files(self):
        spec = json.loads(hybridnav.NavEnv(CONFIG).spec_json)
        self.assertEqual(spec, hybridnav.load_policy(
            os.path.join(SOURCE_DIR, "data", "policies", "td3_clean.safetensors")).spec)


if __name__ == "__main__":
    unittest.main()
