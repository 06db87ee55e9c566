"""Grids, scenes, LiDAR, corruption, the simulator, planners, scoring and the navigator from
Python, against geometry and the command line."""
import json
import math
import os
import unittest

from support import POLICY, SOURCE_DIR, cli, hybridnav, require_module

require_module()
import numpy as np  # noqa: E402

SHARED = os.environ.get("HYBRIDNAV_SHARED_DATA", os.path.join(SOURCE_DIR, "..", "shared", "data"))
OFFICE = os.path.join(SOURCE_DIR, "data", "scenes", "office_01.yaml")


def room(size=200, resolution=0.05, walls=True):
    """A size x size grid; with walls, its border cells occupied."""
    cells = np.zeros((size, size), dtype=np.uint8)
    if walls:
        cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = 1
    return hybridnav.OccupancyGrid(cells, resolution)


class GridAndScene(unittest.TestCase):
    def test_cells_are_a_read_only_view(self):
        cells = np.zeros((30, 40), dtype=np.uint8)
        cells[5, 7] = 1
        cells[6, 8] = 2
        g = hybridnav.OccupancyGrid(cells, 0.1, origin=(1.0, -2.0))
        self.assertEqual((g.width, g.height, g.resolution, g.origin), (40, 30, 0.1, (1.0, -2.0)))
        a, b = g.cells, g.cells
        self.assertTrue(np.shares_memory(a, b))  # both views of the grid's own storage
        self.assertFalse(a.flags.writeable)
        np.testing.assert_array_equal(a, cells)
        self.assertEqual(g.counts(), {"free": 1198, "occupied": 1, "unknown": 1})
        with self.assertRaisesRegex(ValueError, r"cell \(1, 0\) is 7"):
            hybridnav.OccupancyGrid(np.array([[0, 7]], dtype=np.uint8), 0.1)

    def test_scene_file(self):
        s = hybridnav.load_scene(OFFICE)
        self.assertEqual(s.name, "office_01")
        self.assertEqual(s.lidar.beams, 360)
        self.assertAlmostEqual(s.robot_radius, 0.2)
        self.assertEqual(len(s.start), 3)
        with self.assertRaises(hybridnav.InputError) as caught:
            hybridnav.load_scene("/nonexistent/scene.yaml")
        code, _, err = cli("navigate", "--scene", "/nonexistent/scene.yaml")
        self.assertEqual(code, 2)
        self.assertEqual(err.strip(), "hybridnav navigate: " + str(caught.exception))

    def test_map_server_counts(self):
        path = os.path.join(SHARED, "rosmaps", "tb3_sandbox.yaml")
        if not os.path.exists(path):
            self.skipTest("shared data not available")
        c = hybridnav.load_map(path).counts()
        self.assertEqual((c["free"], c["occupied"], c["unknown"]), (7903, 870, 138683))

    def test_barn_reference_length(self):
        barn = os.path.join(SHARED, "barn")
        if not os.path.exists(barn):
            self.skipTest("shared data not available")
        with open(os.path.join(barn, "barn_reference_path_lengths.json")) as f:
            lengths = json.load(f)
        s = hybridnav.load_barn_scene(barn, 6)
        # The published L for the challenge's start x = -2.25 m.
        ref = next(e for e in lengths if e["world"] == 6)["path_len_m_init_m2p25"]
        self.assertAlmostEqual(s.reference_length, ref, places=6)
        self.assertEqual(hybridnav.barn_worlds("test")[:3], [0, 6, 12])


class LidarAndCorruption(unittest.TestCase):
    def test_ranges_to_the_walls(self):
        # Walls are the border cells of a 10 m room: the inner faces at 0.05 m and 9.95 m.
        lidar = hybridnav.Lidar(room(), hybridnav.LidarSpec(beams=360))
        scan = lidar.scan((5.0, 5.0, 0.0))
        self.assertEqual(scan.dtype, np.float32)
        angles = lidar.spec.angles()
        self.assertAlmostEqual(angles[180], 0.0)
        self.assertAlmostEqual(scan[180], 4.95, places=5)  # ahead: +x
        self.assertAlmostEqual(scan[90], 4.95, places=5)  # -y
        self.assertAlmostEqual(scan[135], 4.95 * math.sqrt(2), places=4)  # towards a corner
        x = lidar.cast_ray((2.0, 5.0), math.pi)
        self.assertAlmostEqual(x, 1.95, places=9)

    def test_sectors_in_place(self):
        spec = hybridnav.LidarSpec(beams=360)
        c = hybridnav.Corruption("sectors:fraction=25%,k=1")
        c.reset(4)
        ranges = np.full(360, 3.0, dtype=np.float32)
        c.apply(ranges, spec)  # in place, no copy
        self.assertEqual(int(np.sum(ranges == 0)), 90)
        self.assertEqual(int(np.sum(c.damaged_mask(spec))), 90)
        again = np.full(360, 3.0, dtype=np.float32)
        c.apply(again, spec)  # episode damage: the same sector for the episode
        np.testing.assert_array_equal(ranges, again)
        with self.assertRaisesRegex(ValueError, "float32 array of 360 beams"):
            c.apply(np.zeros(10, dtype=np.float32), spec)
        with self.assertRaisesRegex(ValueError, "unknown|valid"):
            hybridnav.Corruption("melted:p=2")


class SimulatorTest(unittest.TestCase):
    def test_kinematics_and_scan(self):
        scene = hybridnav.Scene(room(), start=(5.0, 5.0, 0.0), goal=(8.0, 5.0))
        sim = hybridnav.Simulator(scene)
        s = sim.reset(seed=1)
        self.assertEqual(s["pose"], (5.0, 5.0, 0.0))
        self.assertEqual(s["scan"].shape, (360,))
        s = sim.step(0.05, 0.0)  # within the acceleration limit (1 m/s^2 x 0.1 s)
        self.assertAlmostEqual(s["pose"][0], 5.005, places=12)
        self.assertAlmostEqual(s["time"], 0.1, places=12)
        with self.assertRaises(ValueError):
            hybridnav.Simulator(scene, collision_mode="bounce")


class PlanningTest(unittest.TestCase):
    def test_straight_line_in_an_empty_map(self):
        grid = room(walls=False)
        for planner, goal in (("thetastar", (8.0, 5.0)), ("astar", (8.0, 1.0))):
            r = hybridnav.plan(grid, (1.0, 1.0), goal, planner=planner)
            self.assertTrue(r.solved, planner)
            self.assertEqual(r.status, "exact")
            self.assertEqual(r.path.shape[1], 3)
            np.testing.assert_allclose(r.path[0, :2], (1.0, 1.0))
            np.testing.assert_allclose(r.path[-1, :2], goal)
            length = float(np.sum(np.hypot(*np.diff(r.path[:, :2], axis=0).T)))
            dist = math.dist((1.0, 1.0), goal)
            self.assertAlmostEqual(length, dist, places=6, msg=planner)
            self.assertAlmostEqual(r.cost, dist, places=6, msg=planner)

    def test_ompl_planner_by_name(self):
        self.assertIn("RRTConnect", hybridnav.planner_names())
        r = hybridnav.plan(room(walls=False), (1.0, 1.0), (8.0, 6.0), planner="RRTConnect",
                           seed=3)
        self.assertTrue(r.solved)
        self.assertGreaterEqual(r.cost, math.dist((1, 1), (8, 6)) - 1e-9)

    def test_detour_around_a_wall(self):
        cells = np.zeros((100, 100), dtype=np.uint8)
        cells[:80, 50] = 1  # a wall at x in [5.0, 5.1) from y = 0 to 8 m
        grid = hybridnav.OccupancyGrid(cells, 0.1)
        r = hybridnav.plan(grid, (2.0, 2.0), (8.0, 2.0), robot_radius=0.2)
        self.assertTrue(r.solved)
        # Around the wall's end (5.05, 8.0) with 0.2 m clearance: at least the two straight
        # legs to that corner.
        self.assertGreater(r.cost, 2 * math.dist((2.0, 2.0), (5.05, 8.2)) - 1e-6)
        self.assertGreater(np.max(r.path[:, 1]), 8.0)

    def test_statuses_and_bad_names(self):
        cells = np.zeros((50, 50), dtype=np.uint8)
        cells[10, 10] = 1
        grid = hybridnav.OccupancyGrid(cells, 0.1)
        self.assertEqual(hybridnav.plan(grid, (1.05, 1.05), (4.0, 4.0)).status, "start_occupied")
        self.assertEqual(hybridnav.plan(grid, (1.0, 1.0), (40.0, 4.0)).status, "out_of_bounds")
        with self.assertRaisesRegex(hybridnav.InputError, "thetastar"):
            hybridnav.plan(grid, (1.0, 1.0), (4.0, 4.0), planner="teleport")
        with self.assertRaisesRegex(ValueError, "2 or 3 numbers"):
            hybridnav.plan(grid, (1.0,), (4.0, 4.0))


class ScoringTest(unittest.TestCase):
    def scene(self, cells):
        return hybridnav.Scene(hybridnav.OccupancyGrid(cells, 0.1), start=(1.0, 5.0),
                               goal=(9.0, 5.0), robot_radius=0.2)

    def test_free_straight_run(self):
        scene = self.scene(np.zeros((100, 100), dtype=np.uint8))
        t = np.linspace(0.0, 16.0, 161)
        traj = np.stack([t, 1.0 + 0.5 * t, np.full_like(t, 5.0), np.zeros_like(t)], 1)
        s = hybridnav.score(scene, traj, reference=8.0)
        self.assertEqual(s.collisions, 0)
        self.assertAlmostEqual(s.distance, 8.0, places=9)
        self.assertAlmostEqual(s.time, 16.0)
        self.assertTrue(s.goal_reached and s.success)
        self.assertAlmostEqual(s.navigation_score, 100.0)
        # Outside the grid counts as occupied: the nearest obstacle is the map edge x = 0,
        # 1 m from the start, less the robot's radius.
        self.assertAlmostEqual(s.min_clearance, 1.0 - 0.2, places=6)

    def test_run_through_a_block(self):
        cells = np.zeros((100, 100), dtype=np.uint8)
        cells[45:55, 48:52] = 1  # x in [4.8, 5.2), y in [4.5, 5.5)
        scene = self.scene(cells)
        t = np.linspace(0.0, 16.0, 161)
        traj = np.stack([t, 1.0 + 0.5 * t, np.full_like(t, 5.0)], 1)  # (n, 3): no heading
        s = hybridnav.score(scene, traj)
        self.assertEqual(s.collisions, 1)
        self.assertFalse(s.success)
        self.assertEqual(s.contacts.shape, (1, 2))
        self.assertAlmostEqual(s.contacts[0, 0], 4.8 - 0.2, delta=0.05 + 1e-9)
        self.assertLess(s.min_clearance, 0.0)
        with self.assertRaisesRegex(ValueError, r"shape \(n, 3\)"):
            hybridnav.score(scene, np.zeros((5, 2)))


class NavigatorTest(unittest.TestCase):
    def test_office_run_matches_navigate(self):
        scene = hybridnav.load_scene(OFFICE)
        nav = hybridnav.Navigator(planner="thetastar", controller="td3", policy=POLICY)
        run = nav.run(scene, seed=1)
        self.assertEqual(run.trajectory.shape[1], 4)
        self.assertEqual(run.twists.shape, (run.trajectory.shape[0], 2))
        self.assertEqual(run.first_plan_status, "exact")
        code, out, err = cli("navigate", "--scene", OFFICE, "--policy", POLICY, "--seed", "1",
                             "--planner", "thetastar", "--json")
        self.assertEqual(code, 0, err)
        ref = json.loads(out)
        row = ref["runs"][0] if "runs" in ref else ref
        self.assertEqual(run.score.success, row["success"])
        self.assertAlmostEqual(run.score.distance, row["distance"], places=6)
        self.assertEqual(run.score.collisions, row["collisions"])
        with self.assertRaisesRegex(ValueError, "controller"):
            hybridnav.Navigator(controller="autopilot")


if __name__ == "__main__":
    unittest.main()
