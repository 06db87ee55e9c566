"""Type stubs of hybridnav._core, the C++ extension behind the hybridnav package."""
from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
SOURCE_DATA_DIR: str
FIRST_HELD_OUT_SEED: int

PoseLike = Sequence[float]  # (x, y) or (x, y, theta): m, m, rad
ConfigLike = Union[str, "PathLike[str]", Mapping[str, Any]]
FloatArray = npt.NDArray[np.float32]
DoubleArray = npt.NDArray[np.float64]

class InputError(ValueError):
    """Bad input (a file, field or value), with the command line's one-line message."""

# --- world -------------------------------------------------------------------------------------

class OccupancyGrid:
    """A 2-D occupancy grid; cell (i, j) = column, row from the lower-left origin."""
    def __init__(self, cells: npt.ArrayLike, resolution: float,
                 origin: PoseLike = (0.0, 0.0)) -> None: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> tuple[float, float]: ...
    @property
    def cells(self) -> npt.NDArray[np.uint8]:
        """Read-only view (height, width): 0 free, 1 occupied, 2 unknown; no copy."""
    def counts(self) -> dict[str, int]: ...

class LidarSpec:
    def __init__(self, beams: int = 360, fov: float = ..., min_range: float = 0.1,
                 max_range: float = 10.0) -> None: ...
    beams: int
    fov: float
    min_range: float
    max_range: float
    def angles(self) -> DoubleArray: ...

class Scene:
    def __init__(self, grid: OccupancyGrid, start: PoseLike, goal: PoseLike,
                 robot_radius: float = 0.2, lidar: LidarSpec = ..., goal_tolerance: float = 0.3,
                 time_limit: float = 100.0, name: str = "scene") -> None: ...
    name: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    goal_tolerance: float
    time_limit: float
    reference_length: Optional[float]
    @property
    def grid(self) -> OccupancyGrid: ...
    @property
    def lidar(self) -> LidarSpec: ...
    @property
    def robot_radius(self) -> float: ...
    @property
    def shape_count(self) -> int: ...
    @property
    def agent_count(self) -> int: ...
    def validate(self) -> None: ...

def load_scene(path: Union[str, "PathLike[str]"]) -> Scene: ...
def parse_scene(text: str, origin: str = "scene.yaml") -> Scene: ...
def load_map(path: str) -> OccupancyGrid: ...
def load_barn_scene(barn_dir: str, index: int, resolution: float = 0.05) -> Scene: ...
def barn_worlds(spec: str) -> list[int]: ...

class Lidar:
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        """Lidar(scene) or Lidar(grid, spec=LidarSpec())."""
    @property
    def spec(self) -> LidarSpec: ...
    def scan(self, pose: PoseLike) -> FloatArray: ...
    def cast_ray(self, origin: PoseLike, angle: float) -> float: ...

class Corruption:
    def __init__(self, spec: str = "") -> None: ...
    def reset(self, seed: int) -> None: ...
    def apply(self, ranges: FloatArray, spec: LidarSpec) -> None:
        """Corrupts a float32 scan in place."""
    def damaged_mask(self, spec: LidarSpec) -> list[bool]: ...
    @property
    def empty(self) -> bool: ...

class Simulator:
    def __init__(self, scene: Scene, dt: float = 0.1, corruption: str = "",
                 collision_mode: str = "end_episode", end_at_goal: bool = True) -> None: ...
    def reset(self, seed: int = 0, start: Optional[PoseLike] = None) -> dict[str, Any]: ...
    def step(self, v: float, w: float) -> dict[str, Any]: ...
    @property
    def scene(self) -> Scene: ...
    @property
    def dt(self) -> float: ...

class TrajectoryScore:
    collisions: int
    contacts: DoubleArray
    min_clearance: float
    mean_clearance: float
    distance: float
    time: float
    goal_reached: bool
    success: bool
    timed_out: bool
    reference_length: Optional[float]
    length_ratio: float
    spl: float
    navigation_score: float
    barn_score_k2: float
    barn_score_k4: float

def score(scene: Scene, trajectory: npt.ArrayLike,
          reference: Optional[float] = None) -> TrajectoryScore: ...
def load_trajectory_csv(path: str) -> DoubleArray: ...

# --- planning ----------------------------------------------------------------------------------

class PlanResult:
    status: str
    path: DoubleArray  # (n, 3) [x, y, theta]
    cost: float
    solve_time: float
    solved: bool
    def __bool__(self) -> bool: ...

def plan(map: Union[OccupancyGrid, Scene], start: PoseLike, goal: PoseLike,
         planner: str = "RRTConnect+guided", robot_radius: Optional[float] = None,
         clearance_margin: float = 0.0, time_limit: float = 1.0, seed: int = 1,
         unknown_is_free: bool = False) -> PlanResult: ...
def planner_names() -> list[str]: ...
def controller_names() -> list[str]: ...

class NavigationRun:
    reached_goal: bool
    timed_out: bool
    collisions: int
    replans: int
    recoveries: int
    first_plan_status: str
    trajectory: DoubleArray  # (n, 4) [t, x, y, theta]
    twists: DoubleArray  # (n, 2) [v, w]
    path: DoubleArray
    first_path: DoubleArray
    waypoints: DoubleArray
    score: TrajectoryScore
    wall_time: float

class Navigator:
    def __init__(self, planner: str = "RRTConnect+guided", controller: str = "policy", policy: str = "",
                 corruption: str = "", map: str = "known", fill_dead_beams: bool = True,
                 track_obstacles: bool = True, margin: float = 0.15,
                 safety_filter: bool = False, robot: str = "") -> None: ...
    planner: str
    controller: str
    corruption: str
    def run(self, scene: Scene, seed: int = 0) -> NavigationRun: ...

# --- learning ----------------------------------------------------------------------------------

class Policy:
    """A trained actor: call it on (dim,) or (batch, dim) float32 observations."""
    def __call__(self, obs: npt.ArrayLike) -> FloatArray: ...
    input_dim: int
    output_dim: int
    spec: dict[str, Any]
    config: dict[str, Any]
    metadata: dict[str, str]
    source: str
    waypoints: Optional[tuple[float, float]]

def load_policy(path: str) -> Policy: ...

class NavEnv:
    def __init__(self, config: ConfigLike, seed: int = 0, eval: bool = False,
                 base_dir: Optional[str] = None) -> None: ...
    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[FloatArray, dict[str, Any]]: ...
    def step(self, action: npt.ArrayLike
             ) -> tuple[FloatArray, float, bool, bool, dict[str, Any]]: ...
    observation_dim: int
    observation_bounds: tuple[FloatArray, FloatArray]
    spec_json: str
    max_steps: int
    held_out: bool
    stage: int
    pose: tuple[float, float, float]
    goal: tuple[float, float, float]
    waypoints: DoubleArray
    scene: Scene

class VecNavEnv:
    def __init__(self, n: int, config: ConfigLike, seed: int = 0, eval: bool = False,
                 base_dir: Optional[str] = None, threads: int = 1) -> None: ...
    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[FloatArray, dict[str, Any]]: ...
    def step(self, actions: npt.ArrayLike) -> tuple[FloatArray, DoubleArray, npt.NDArray[np.bool_],
                                                    npt.NDArray[np.bool_], dict[str, Any]]: ...
    num_envs: int
    observation_dim: int
    observation_bounds: tuple[FloatArray, FloatArray]
    spec_json: str
    max_steps: int

def evaluate(policy: Policy, env: NavEnv, episodes: int = 100,
             seed: int = ...) -> dict[str, Any]: ...
