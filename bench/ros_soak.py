#!/usr/bin/python3
"""Soak over ROS (issue 20 item 6): coffee runs in a row through scripts/coffee_run.sh (the whole
launch: sim, base_control, navigation, pan_tilt, stereo_vision, text_to_speech, coffee_task,
stand_in_line, order_coffee), each node's resident memory sampled once a second from /proc.

  /usr/bin/python3 bench/ros_soak.py [--runs 20] [--build build] [--out build/ros_soak]
                                     [--realtime-factor 4] [--bound-mib 64] [--port 11395]

Run i takes the coffee scenario i mod 5 of data/scenarios/coffee*.yaml (sorted) with seed
1 + i div 5. A node's "start" RSS is its first sample 20 s (wall) after it appeared, once its
buffers are allocated; its "end" RSS is its last sample. OUT/runs.csv keeps a row per node per
run (appended: a stopped soak resumes), OUT/run_I.log each run's launch output; a markdown
summary goes to stdout. Exit status 1 when a run was not delivered, a node died during its run
(roslaunch's "process has died" for any node but order_coffee, which ends the run), or a node
grew by more than --bound-mib within a run.

The nodes are found by their command line: roslaunch passes each one
__log:=$ROS_HOME/log/..., and ROS_HOME is this soak's own directory, so no other ROS graph on the
machine is counted.
"""
import argparse
import csv
import glob
import os
import re
import shutil
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from soak import rss_kb  # noqa: E402  (the CLI soak's /proc reader)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIELDS = ["run", "scenario", "seed", "exit", "wall_s", "node", "rss_start_kb", "rss_end_kb",
          "rss_max_kb", "died", "outcome"]
SETTLE_S = 20.0


def nodes_of(ros_home):
    """{node name: pid} of the processes launched under ros_home."""
    found = {}
    marker = ("__log:=" + ros_home + "/").encode()
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if not any(a.startswith(marker) for a in argv):
            continue
        name = next((a[len(b"__name:="):].decode() for a in argv if a.startswith(b"__name:=")),
                    None)
        if name:
            found[name] = int(pid)
    return found


def run_one(args, scenario, seed, ros_home, log_path):
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:/bin:/usr/sbin:/sbin:" + env.get("PATH", "")
    env["ROS_HOME"] = ros_home
    env["ROS_MASTER_URI"] = f"http://127.0.0.1:{args.port}"
    cmd = ["bash", os.path.join(ROOT, "scripts/coffee_run.sh"), args.build,
           f"scenario:={scenario}", f"seed:={seed}", f"realtime_factor:={args.realtime_factor}"]
    start = time.monotonic()
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        first_seen, start_rss, end_rss, max_rss = {}, {}, {}, {}
        while proc.poll() is None:
            now = time.monotonic() - start
            alive = nodes_of(ros_home)
            for name, pid in alive.items():
                r = rss_kb(pid)
                if r is None:
                    continue
                first_seen.setdefault(name, now)
                if name not in start_rss and now - first_seen[name] >= SETTLE_S:
                    start_rss[name] = r
                end_rss[name] = r
                max_rss[name] = max(max_rss.get(name, 0), r)
            time.sleep(1.0)
    wall = time.monotonic() - start
    text = open(log_path, errors="replace").read()
    outcome = "delivered" if re.search(r"^order_coffee: result: delivered", text, re.M) else \
        next((l for l in reversed(text.splitlines()) if "order_coffee: result" in l),
             "no result")
    # order_coffee ends the launch when it has the result; any other death is a fault.
    died = set(re.findall(r"^\S*\[([\w/]+)-\d+\] process has died", text, re.M)) - {"order_coffee"}
    rows = []
    for name in sorted(end_rss):
        rows.append({"node": name, "rss_start_kb": start_rss.get(name, end_rss[name]),
                     "rss_end_kb": end_rss[name], "rss_max_kb": max_rss[name],
                     "died": int(name in died)})
    return proc.returncode, wall, outcome[:120], rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build/ros_soak"))
    ap.add_argument("--realtime-factor", type=float, default=4.0)
    ap.add_argument("--bound-mib", type=float, default=64.0,
                    help="largest RSS growth of a node within a run")
    ap.add_argument("--port", type=int, default=11395, help="the runs' master port")
    args = ap.parse_args()
    if args.runs < 1 or not 0 < args.realtime_factor <= 100 or args.bound_mib <= 0:
        ap.error("--runs >= 1, --realtime-factor in (0, 100], --bound-mib > 0")
    args.build = os.path.abspath(args.build)
    if not os.path.isfile(os.path.join(args.build, "devel/setup.bash")):
        ap.error(f"no {args.build}/devel/setup.bash: build the package first")
    scenarios = sorted(glob.glob(os.path.join(ROOT, "data/scenarios/coffee*.yaml")))
    os.makedirs(args.out, exist_ok=True)
    out_dir = os.path.abspath(args.out)
    table = os.path.join(out_dir, "runs.csv")
    done = []
    if os.path.exists(table):
        with open(table) as f:
            done = list(csv.DictReader(f))
    runs_done = {int(r["run"]) for r in done}
    new_file = not os.path.exists(table)
    with open(table, "a", newline="") as f:
        out = csv.DictWriter(f, FIELDS)
        if new_file:
            out.writeheader()
        for i in range(args.runs):
            if i in runs_done:
                continue
            scenario = scenarios[i % len(scenarios)]
            seed = 1 + i // len(scenarios)
            ros_home = os.path.join(out_dir, f"ros_home_{i}")
            shutil.rmtree(ros_home, ignore_errors=True)
            os.makedirs(ros_home)
            code, wall, outcome, rows = run_one(args, scenario, seed, ros_home,
                                                os.path.join(out_dir, f"run_{i}.log"))
            shutil.rmtree(ros_home, ignore_errors=True)
            for r in rows:
                r.update({"run": i, "scenario": os.path.basename(scenario), "seed": seed,
                          "exit": code, "wall_s": f"{wall:.1f}", "outcome": outcome})
                out.writerow(r)
                done.append({k: str(v) for k, v in r.items()})
            f.flush()
            grown = max(((r["rss_end_kb"] - r["rss_start_kb"]) / 1024 for r in rows),
                        default=0.0)
            print(f"run {i:2d} {os.path.basename(scenario):20s} seed {seed} exit {code} "
                  f"{wall:6.1f} s  {len(rows)} nodes  worst growth {grown:+.1f} MiB  {outcome}",
                  flush=True)
    return summarize(done, args.bound_mib)


def summarize(done, bound_mib):
    runs = {}
    for r in done:
        runs.setdefault(int(r["run"]), []).append(r)
    delivered = sum(1 for rows in runs.values() if rows[0]["outcome"] == "delivered")
    print(f"\n{len(runs)} runs: {delivered} delivered\n")
    by_node = {}
    for i in sorted(runs):
        for r in runs[i]:
            by_node.setdefault(r["node"], []).append(r)
    print("| node | runs | RSS start, first run [MiB] | RSS end, first run [MiB] | "
          "RSS end, last run [MiB] | growth within a run, worst [MiB] | peak [MiB] |")
    print("|---|---|---|---|---|---|---|")
    bad = len(runs) - delivered
    for name, rows in sorted(by_node.items()):
        growth = [(int(r["rss_end_kb"]) - int(r["rss_start_kb"])) / 1024 for r in rows]
        peak = max(int(r["rss_max_kb"]) for r in rows) / 1024
        mib = lambda kb: int(kb) / 1024  # noqa: E731
        print(f"| {name} | {len(rows)} | {mib(rows[0]['rss_start_kb']):.1f} | "
              f"{mib(rows[0]['rss_end_kb']):.1f} | {mib(rows[-1]['rss_end_kb']):.1f} | "
              f"{max(growth):+.1f} | {peak:.1f} |")
        bad += sum(1 for g in growth if g > bound_mib)
    for i, rows in sorted(runs.items()):
        for r in rows:
            if r["died"] == "1":
                print(f"run {i}: {r['node']} died during the run")
                bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
