"""hybridnav from Python: the navigation environment, planners, scoring and policies.

The C++ library behind a pybind11 module (hybridnav._core). The environments follow the
Gymnasium API without importing gymnasium:

    import hybridnav
    env = hybridnav.NavEnv("data/configs/td3_clean.yaml", seed=1)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step([0.5, 0.0])

`VecNavEnv(n, config)` steps n of them in C++ with the GIL released and resets each one whose
episode ended (the final observation in info["final_observation"], as Gymnasium's vector API).
With gymnasium installed the spaces are gymnasium.spaces.Box, NavEnv is a gymnasium.Env and
"hybridnav/Nav-v0" is registered; without it they are hybridnav.Box (shape, dtype, low, high).
Bad input raises hybridnav.InputError (a ValueError) with the command line's one-line message.
"""

import os

import numpy as np

from . import _core
from ._core import (
    FIRST_HELD_OUT_SEED,
    SOURCE_DATA_DIR,
    Corruption,
    InputError,
    Lidar,
    LidarSpec,
    NavigationRun,
    Navigator,
    OccupancyGrid,
    PlanResult,
    Policy,
    Scene,
    Simulator,
    TrajectoryScore,
    __version__,
    barn_worlds,
    controller_names,
    evaluate,
    load_barn_scene,
    load_map,
    load_policy,
    load_scene,
    load_trajectory_csv,
    parse_scene,
    plan,
    planner_names,
    score,
)
from ._spaces import Box

try:
    import gymnasium as _gym
except ImportError:  # the module never needs it
    _gym = None

__all__ = [
    "Box", "Corruption", "FIRST_HELD_OUT_SEED", "InputError", "Lidar", "LidarSpec",
    "NavEnv", "NavigationRun", "Navigator", "OccupancyGrid", "PlanResult", "Policy", "Scene",
    "Simulator", "TrajectoryScore", "VecNavEnv", "barn_worlds", "controller_names", "data_path",
    "evaluate", "load_barn_scene", "load_map", "load_policy", "load_scene",
    "load_trajectory_csv", "parse_scene", "plan", "planner_names", "score",
]


def _box(low, high, shape=None):
    if _gym is not None:
        return _gym.spaces.Box(low, high, shape, dtype=np.float32)
    return Box(low, high, shape, dtype=np.float32)


def data_path(*parts):
    """A path inside the data/ folder of the source tree this module was built from."""
    return os.path.join(SOURCE_DATA_DIR, *parts)


_EnvBase = (_gym.Env,) if _gym is not None else ()


class NavEnv(_core.NavEnv, *_EnvBase):
    """The navigation environment with the Gymnasium API.

    NavEnv(config, seed=0, eval=False, base_dir=None): config is a training config file (its
    env: block, e.g. data/configs/td3_clean.yaml) or a dict (a whole config or the env: block;
    relative paths against base_dir, default the working folder). eval=True gives the held-out
    copy that `hybridnav eval` evaluates. reset(seed=s) runs the C++ NavEnv::reset(s); each
    reset() without a seed takes the next one (s + 1, ...), starting from `seed`.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, config, seed=0, eval=False, base_dir=None):
        _core.NavEnv.__init__(self, config, seed, eval, base_dir)
        low, high = self.observation_bounds
        self.observation_space = _box(low, high)
        self.action_space = _box(-1.0, 1.0, (2,))

    def close(self):
        """Nothing to release (Gymnasium API)."""


class VecNavEnv(_core.VecNavEnv):
    """n navigation environments stepped together in C++ (Gymnasium's vector API).

    VecNavEnv(n, config, seed=0, eval=False, base_dir=None, threads=1): environment i starts
    from seed + i and takes seeds seed + i + k n after, so no two episodes share a seed. step()
    returns stacked arrays; an environment whose episode ended is reset at once, its final
    observation and info kept in info["final_observation"] and info["final_info"] (object
    arrays, None elsewhere) with the masks info["_final_observation"], info["_final_info"].
    threads > 1 steps the environments on that many threads (the results do not change).
    """

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}
    render_mode = None

    def __init__(self, n, config, seed=0, eval=False, base_dir=None, threads=1):
        _core.VecNavEnv.__init__(self, n, config, seed, eval, base_dir, threads)
        low, high = self.observation_bounds
        self.single_observation_space = _box(low, high)
        self.single_action_space = _box(-1.0, 1.0, (2,))
        self.observation_space = _box(np.tile(low, (n, 1)), np.tile(high, (n, 1)))
        self.action_space = _box(-1.0, 1.0, (n, 2))

    def close(self):
        """Nothing to release (Gymnasium API)."""


if _gym is not None:
    try:
        _gym.register(id="hybridnav/Nav-v0", entry_point="hybridnav:NavEnv")
    except Exception:  # already registered (a reload)
        pass
