"""One set of method defaults: `hybridnav navigate`, Python's Navigator and the office example
drive office_01 (seed 1, a quarter of the view dead) with the same defaults and must drive the
same run."""
import json
import os
import re
import shutil
import subprocess
import tempfile
import unittest

from support import SOURCE_DIR, cli, hybridnav, require_module, require_tool

EXAMPLE = os.environ.get("HYBRIDNAV_EXAMPLE_OFFICE", "")
SCENE = os.path.join(SOURCE_DIR, "data", "scenes", "office_01.yaml")
DAMAGE = "sectors:fraction=25%,k=2"


class SameDefaultsEverywhere(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        require_module()

    def test_navigate_python_and_the_example_drive_the_same_run(self):
        code, out, err = cli("navigate", "--scene", SCENE, "--runs", "1", "--seed", "1",
                             "--corruption", DAMAGE, "--json")
        self.assertEqual(code, 0, err)
        report = json.loads(out)
        row = report["runs"][0]
        self.assertEqual(report["planner"], hybridnav.Navigator().planner)
        self.assertEqual(report["controller"], hybridnav.Navigator().controller)

        run = hybridnav.Navigator(corruption=DAMAGE).run(hybridnav.load_scene(SCENE), seed=1)
        self.assertEqual(run.collisions, row["collisions"])
        self.assertAlmostEqual(run.score.distance, row["distance"], places=6)
        self.assertAlmostEqual(run.score.time, row["time"], places=6)

        require_tool(EXAMPLE, "the office example")
        folder = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, folder)
        done = subprocess.run([EXAMPLE, os.path.join(folder, "office.png")], capture_output=True,
                              text=True)
        line = next(l for l in done.stdout.splitlines() if l.startswith("office_01"))
        distance, collisions = re.split(r"\s+", line)[1:3]
        self.assertAlmostEqual(float(distance), row["distance"], places=2)
        self.assertEqual(int(collisions), row["collisions"])


if __name__ == "__main__":
    unittest.main()
