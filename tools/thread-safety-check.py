#!/usr/bin/python3
"""Clang's thread-safety analysis over the sources that annotate their locks.

  thread-safety-check.py BUILD_DIR FILE...

Reads each FILE's compile command from BUILD_DIR/compile_commands.json, runs
it with clang++ -fsyntax-only -Wthread-safety -Werror=thread-safety, and
fails on any finding. The project builds with GCC, which does not check
ABSL_GUARDED_BY and friends; this makes the annotations promises.
"""
import json
import os
import shlex
import shutil
import subprocess
import sys


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    build, files = sys.argv[1], sys.argv[2:]
    clang = shutil.which("clang++") or shutil.which("clang++-14")
    if clang is None:
        print("thread-safety-check: clang++ is not installed (tools/install-deps.sh "
              "installs it); cannot check the lock annotations")
        return 1
    with open(os.path.join(build, "compile_commands.json")) as f:
        commands = {os.path.realpath(e["file"]): e for e in json.load(f)}
    failed = 0
    for name in files:
        entry = commands.get(os.path.realpath(name))
        if entry is None:
            print(f"thread-safety-check: {name} is not in compile_commands.json")
            failed += 1
            continue
        args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
        kept = []
        skip = False
        for a in args[1:]:
            if skip:
                skip = False
                continue
            if a == "-o":
                skip = True
                continue
            if a in ("-c",) or a.startswith("-Werror") or a.startswith("-W"):
                continue
            kept.append(a)
        command = [clang, "-fsyntax-only", "-Wthread-safety", "-Werror=thread-safety",
                   "-Wno-unknown-warning-option"] + kept
        result = subprocess.run(command, cwd=entry["directory"], capture_output=True, text=True)
        if result.returncode != 0:
            print(f"thread-safety-check: {name}:\n{result.stderr}")
            failed += 1
        else:
            print(f"thread-safety-check: {name}: ok")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
