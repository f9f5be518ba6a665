#!/usr/bin/env python3
"""The Python package's overhead: the same run through `sss-slam run` and `sss_slam.run`.

Each is a whole process (interpreter start and import included for Python), run in turn,
ROUNDS times; wall time and peak RSS come from wait4. Prints the medians and the ratio
Python / CLI.

Usage: bench_python.py BUILD_DIR [PRESET] [SEED] [ROUNDS]   (default paper 1 3)
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd, env=None):
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit(f"bench_python: {' '.join(cmd)} exited {proc.returncode}")
    return seconds, usage.ru_maxrss / 1024.0


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    preset = sys.argv[2] if len(sys.argv) > 2 else "paper"
    seed = sys.argv[3] if len(sys.argv) > 3 else "1"
    rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    cli = os.path.join(build, "apps", "sss_slam", "sss-slam")
    python = "/usr/bin/python3"
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(build), "python"))
    with tempfile.TemporaryDirectory() as work:
        survey = os.path.join(work, "survey")
        subprocess.run([cli, "simulate", "--preset", preset, "--seed", seed, "--no-previews", "--out", survey],
                       check=True, stdout=subprocess.DEVNULL)
        script = f"import sss_slam; sss_slam.run({survey!r}, out={os.path.join(work, 'py')!r})"
        times = {"cli": [], "python": []}
        memory = {"cli": [], "python": []}
        for _ in range(rounds):
            for name, cmd, e in (("cli", [cli, "run", survey, "--out", os.path.join(work, "cli")], None),
                                 ("python", [python, "-c", script], env)):
                s, m = timed(cmd, e)
                times[name].append(s)
                memory[name].append(m)
    c, p = statistics.median(times["cli"]), statistics.median(times["python"])
    print(f"bench_python: {preset} seed {seed}, {rounds} rounds, whole process, wall time and peak RSS (wait4)")
    print(f"  sss-slam run      {c:7.2f} s  {statistics.median(memory['cli']):6.0f} MiB  (runs: "
          + ", ".join(f"{t:.2f}" for t in times["cli"]) + " s)")
    print(f"  sss_slam.run      {p:7.2f} s  {statistics.median(memory['python']):6.0f} MiB  (runs: "
          + ", ".join(f"{t:.2f}" for t in times["python"]) + " s)")
    print(f"  python / cli      {p / c:7.3f}  (overhead {100.0 * (p / c - 1.0):+.1f} %)")


if __name__ == "__main__":
    main()
