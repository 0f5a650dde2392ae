"""The planner example of docs/python.md runs as written, against a fresh
hyselamd."""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from test_client import Daemon

DOCS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "docs", "python.md")


class DocsTest(unittest.TestCase):
    def test_the_planner_example_runs(self):
        with open(DOCS) as f:
            blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
        self.assertEqual(len(blocks), 1)
        directory = tempfile.mkdtemp()
        daemon = Daemon(directory)
        try:
            environment = dict(os.environ, HYSELAM_ADDRESS=daemon.address)
            for _ in range(2):  # a second run finds the map made by the first
                run = subprocess.run([sys.executable, "-c", blocks[0]], env=environment,
                                     capture_output=True, text=True, timeout=60)
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assertIn("through ['corridor', 'kitchen', 'lab'] 8.0 m", run.stdout)
                self.assertIn("the first aid kit is on the shelf in the kitchen", run.stdout)
                self.assertIn("nothing there: NOT_FOUND", run.stdout)
                self.assertIn("map version", run.stdout)
        finally:
            daemon.stop()
            shutil.rmtree(directory)


if __name__ == "__main__":
    unittest.main()
