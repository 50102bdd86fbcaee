"""The big-log benchmark of issue 35: a 10-minute 1 kHz log (600 000 rows of CSV) read and
drawn as a 30-s animation, against the same animation of a simulated scene.

    python3 benches/recorded.py [--bin target/release/rotviz] [--runs 3]

Prints, for each run (interleaved): the time to read the log (`rotviz simulate` of the
recorded scene at 1 fps, which reads and checks every row), the time and peak RSS of the
recorded animation (30 s at 30 fps, 320x180 APNG), and of the simulated one (the torque-free
motion that wrote the log); then medians and ranges. Timings are not asserted anywhere.
"""

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(args):
    """Seconds and peak RSS (MB) of one command (its own rusage, from wait4)."""
    start = time.perf_counter()
    child = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise SystemExit(f"{args} exited {child.returncode}")
    return seconds, usage.ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", default="target/release/rotviz")
    parser.add_argument("--runs", type=int, default=3)
    opts = parser.parse_args()
    rotviz = str(Path(opts.bin).resolve())
    work = Path(tempfile.mkdtemp(prefix="rotviz-bench-recorded-"))
    source = work / "source.toml"
    source.write_text(
        'name = "source"\n[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 2.0\n'
        '[motion]\ntype = "torque_free"\neuler_deg = [10.0, 40.0, -20.0]\n'
        'omega = [0.8, -0.3, 2.1]\nduration = 600.0\n[output]\nfps = 1000.0\n'
        "max_frames = 1000000\nsize = [320, 180]\n"
    )
    simulated_csv = work / "simulated.csv"
    subprocess.run([rotviz, "simulate", str(source), "--out", str(simulated_csv)], check=True)
    # A log as a flight controller writes one: time and the quaternion of R = Aᵀ, 5 columns.
    log = work / "log.csv"
    rows = 0
    with open(simulated_csv) as src, open(log, "w") as out:
        header = next(src).strip().split(",")
        t_at, a_at = header.index("t"), header.index("a11")
        out.write("t,qw,qx,qy,qz\n")
        for line in src:
            v = line.split(",")
            a = [float(x) for x in v[a_at:a_at + 9]]
            # R = Aᵀ: r[i][j] = a[j][i].
            r = [[a[3 * j + i] for j in range(3)] for i in range(3)]
            w = math.sqrt(max(0.0, 1 + r[0][0] + r[1][1] + r[2][2])) / 2
            x = math.copysign(math.sqrt(max(0.0, 1 + r[0][0] - r[1][1] - r[2][2])) / 2, r[2][1] - r[1][2])
            y = math.copysign(math.sqrt(max(0.0, 1 - r[0][0] + r[1][1] - r[2][2])) / 2, r[0][2] - r[2][0])
            z = math.copysign(math.sqrt(max(0.0, 1 - r[0][0] - r[1][1] + r[2][2])) / 2, r[1][0] - r[0][1])
            out.write(f"{v[t_at]},{w:.9f},{x:.9f},{y:.9f},{z:.9f}\n")
            rows += 1
    simulated_csv.unlink()
    print(f"log: {rows} rows, {log.stat().st_size / 1e6:.1f} MB", flush=True)
    recorded = work / "recorded.toml"
    recorded.write_text(
        'name = "recorded"\n[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 2.0\n'
        '[motion]\ntype = "recorded"\nfile = "log.csv"\nspeed = 20.0\n'
        "[output]\nfps = 30.0\nsize = [320, 180]\n"
    )
    # The simulated scene drawn over the same 30 s (the first 30 s of its motion).
    simulated = work / "simulated.toml"
    simulated.write_text(source.read_text().replace("duration = 600.0", "duration = 30.0").replace("fps = 1000.0", "fps = 30.0"))
    one_fps = work / "read.toml"
    one_fps.write_text(recorded.read_text().replace("fps = 30.0", "fps = 1.0"))
    results = {"read": [], "recorded": [], "simulated": []}
    peaks = {"recorded": [], "simulated": []}
    for _ in range(opts.runs):
        seconds, _ = run([rotviz, "simulate", str(one_fps), "--out", str(work / "read.csv")])
        results["read"].append(seconds)
        for name, scene in (("recorded", recorded), ("simulated", simulated)):
            seconds, peak = run([rotviz, "render", str(scene), "--out", str(work / f"{name}.apng"), "--quiet"])
            results[name].append(seconds)
            peaks[name].append(peak)
    for name, values in results.items():
        print(f"{name}: median {statistics.median(values):.2f} s (range {min(values):.2f}–{max(values):.2f})")
    for name, values in peaks.items():
        print(f"{name}: peak RSS up to {max(values):.0f} MB")


if __name__ == "__main__":
    sys.exit(main())
