#!/usr/bin/python3
"""Chat users talking to the map through hyselam-xmpp at once.

    /usr/bin/python3 bench/xmpp_load.py [--users 20] [--seconds 60] [--rate 1]

Starts a private Prosody, hyselamd and hyselam-xmpp (build/bin) on free
loopback ports, loads the example floor, then has N chat users (slixmpp)
each send one question a second for T seconds and times every reply. The
baseline is the same Converse call made directly over gRPC (the Python
client), measured in the same run. Goals: every message answered, median
reply <= 2x the direct call, p99 <= 200 ms.
"""

import argparse
import asyncio
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "clients", "xmpp", "tests"))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))

from hyselam_client import Client  # noqa: E402
from test_bridge import (PROSODY, Person, free_port, wait_for_port,  # noqa: E402
                         write_bridge_config, write_prosody_config)

QUESTION = "where is the red mug?"


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(len(values) * p / 100))]


async def user_load(person, seconds, rate, latencies, missing):
    sent = 0
    interval = 1.0 / rate
    # People do not type in step: each starts at a random moment of the first interval.
    await asyncio.sleep(random.random() * interval)
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        t0 = time.perf_counter()
        person.say(QUESTION)
        sent += 1
        try:
            await person.reply(10, containing="mug")
            latencies.append((time.perf_counter() - t0) * 1000)
        except (AssertionError, asyncio.TimeoutError):
            missing.append(person.boundjid.bare)
        await asyncio.sleep(max(0, interval - (time.perf_counter() - t0)))
    return sent


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--users", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=60)
    parser.add_argument("--rate", type=float, default=1.0)
    args = parser.parse_args()
    directory = tempfile.mkdtemp()
    processes = []
    try:
        xmpp_port, server_port = free_port(), free_port()
        users = [f"u{k}" for k in range(args.users)]
        prosody_config = write_prosody_config(directory, xmpp_port, ["bot"] + users)
        processes.append(subprocess.Popen([PROSODY, "-F", "--config", prosody_config],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        processes.append(subprocess.Popen(
            [os.path.join(ROOT, "build", "bin", "hyselamd"), "--listen",
             f"127.0.0.1:{server_port}", "--db", os.path.join(directory, "h.db"),
             "--log-level", "warning"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        assert wait_for_port(xmpp_port) and wait_for_port(server_port)
        cli = [os.path.join(ROOT, "build", "bin", "hyselam"), "--server", f"127.0.0.1:{server_port}"]
        examples = os.path.join(ROOT, "examples")
        subprocess.run(cli + ["map", "create", "office"], check=True, capture_output=True)
        subprocess.run(cli + ["map", "upload", "office", os.path.join(examples, "floor.yaml")],
                       check=True, capture_output=True)
        subprocess.run(cli + ["robot", "pose", "office", "r1"] +
                       open(os.path.join(examples, "robot.txt")).read().split(),
                       check=True, capture_output=True)
        subprocess.run(cli + ["tell", "office", "--robot", "r1",
                              open(os.path.join(examples, "description.txt")).read()],
                       check=True, capture_output=True)
        config = write_bridge_config(directory, xmpp_port, server_port, ["@localhost"],
                                     'default_map: "office"\nmax_messages_per_second: 10\n')
        processes.append(subprocess.Popen([os.path.join(ROOT, "build", "bin", "hyselam-xmpp"),
                                           "--config", config],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))

        # Baseline: the same question as a direct Converse call.
        direct = []
        with Client(f"127.0.0.1:{server_port}") as client:
            for i in range(300):
                t0 = time.perf_counter()
                client.ask("office", QUESTION, user="baseline@localhost")
                if i >= 20:
                    direct.append((time.perf_counter() - t0) * 1000)

        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        people = []
        for user in users:
            person = Person(f"{user}@localhost", user + "-password")
            person.connect(("127.0.0.1", xmpp_port), disable_starttls=True)
            people.append(person)
        loop.run_until_complete(asyncio.wait_for(
            asyncio.gather(*(p.ready.wait() for p in people)), 60))
        # Wait for the bot: the first user's status gets an answer.
        deadline = time.time() + 30
        while time.time() < deadline:
            people[0].say("status")
            try:
                loop.run_until_complete(people[0].reply(1))
                break
            except (AssertionError, asyncio.TimeoutError):
                continue
        latencies, missing = [], []
        sent = loop.run_until_complete(asyncio.gather(
            *(user_load(p, args.seconds, args.rate, latencies, missing) for p in people)))
        for person in people:
            person.disconnect()
        loop.run_until_complete(asyncio.sleep(0.5))

        total = sum(sent)
        print(f"{args.users} chat users, {args.rate:g} message/s each, {args.seconds:g} s: "
              f"{total} messages, {len(latencies)} answered, {len(missing)} unanswered")
        print(f"direct Converse   median {statistics.median(direct):7.2f} ms   "
              f"p99 {percentile(direct, 99):7.2f} ms")
        print(f"through the chat  median {statistics.median(latencies):7.2f} ms   "
              f"p99 {percentile(latencies, 99):7.2f} ms")
        print(f"ratio of medians: {statistics.median(latencies) / statistics.median(direct):.2f} "
              f"(goal <= 2); p99 goal <= 200 ms")
    finally:
        for process in reversed(processes):
            process.terminate()
            process.wait(20)
        shutil.rmtree(directory)


if __name__ == "__main__":
    main()
