#!/usr/bin/python3
"""The Python client's query call against the C++ round trip, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_client.py [--calls N]

Starts hyselamd (build/bin) on 127.0.0.1:0, makes a map of 100 rooms with
the Python client, then times PlaceAt N times in a row from Python and from
C++ (build/bench/query_roundtrip, the CLI's code path), and prints both
medians and their ratio (goal <= 1.5). Process start-up is excluded on both
sides; 50 warm-up calls are not counted.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "clients", "python", "tests"))

from hyselam_client import Client  # noqa: E402
from test_client import Daemon  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--calls", type=int, default=2000)
    args = parser.parse_args()
    os.environ.setdefault("HYSELAMD", os.path.join(ROOT, "build", "bin", "hyselamd"))
    directory = tempfile.mkdtemp()
    daemon = Daemon(directory, "--log-level", "warning")
    try:
        with Client(daemon.address) as client:
            client.create_map("bench")
            for k in range(100):
                x, y = 4.0 * (k % 10), 4.0 * (k // 10)
                client.add_place("bench", f"room {k}", [(x, y), (x + 4, y), (x + 4, y + 4), (x, y + 4)])
            times = []
            for i in range(args.calls + 50):
                start = time.perf_counter()
                client.place_at("bench", 21.0, 21.0)
                elapsed = (time.perf_counter() - start) * 1e6
                if i >= 50:
                    times.append(elapsed)
        times.sort()
        python_median, python_p99 = statistics.median(times), times[len(times) * 99 // 100]
        out = subprocess.run([os.path.join(ROOT, "build", "bench", "query_roundtrip"), "--server",
                              daemon.address, "--map", "bench", "--x", "21", "--y", "21",
                              "--calls", str(args.calls)],
                             check=True, capture_output=True, text=True).stdout.split()
        cpp_median, cpp_p99 = float(out[0]), float(out[1])
        print(f"PlaceAt, {args.calls} calls in a row, map of 100 places")
        print(f"C++ (the CLI's stub)  median {cpp_median:8.1f} us   p99 {cpp_p99:8.1f} us")
        print(f"Python hyselam_client median {python_median:8.1f} us   p99 {python_p99:8.1f} us")
        print(f"ratio Python / C++ median: {python_median / cpp_median:.2f} (goal <= 1.5)")
    finally:
        daemon.stop()
        shutil.rmtree(directory)


if __name__ == "__main__":
    main()
