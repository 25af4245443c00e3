"""Each planner (SWAP and both baselines) flies a full small-world mission the way a user runs
one, through `tools/swap demo` (tools/demo.py): real services, the simulator's report, and the
demo's summary.json. Checks: the mission ends by itself with a report, no collision, and the
report carries the ground truth per semantic (one entry per semantic of the world, with its area
and coverage) and the coverage-over-time series.

    test_demo_planners.py --bin DIR --world W --planner swap|gbplanner|gbplanner_mod [--min-coverage P]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, run, unique_domain  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--planner", required=True, choices=["swap", "gbplanner", "gbplanner_mod"])
parser.add_argument("--duration", type=float, default=600, help="[s] mission time")
parser.add_argument("--min-coverage", type=float, default=0.0, help="[%%] final ground-truth coverage")
args = parser.parse_args()


def test():
    semantics = {int(m.group(1)) for m in re.finditer(r"^\s*semantic:\s*(\d+)", open(args.world).read(), re.M)}
    with tempfile.TemporaryDirectory(prefix=f"swap-demo-{args.planner}-") as out:
        env = dict(os.environ, SWAP_DOMAIN_ID=str(unique_domain()), SWAP_FOXGLOVE_PORT="0")
        argv = [sys.executable, os.path.join(ROOT, "tools", "demo.py"), "--world", args.world, "--planner",
                args.planner, "--duration", str(args.duration), "--bin", args.bin, "--out", out, "--quiet",
                "--wall-timeout", "400"]
        print(f"running {' '.join(argv)}", flush=True)
        done = subprocess.run(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=480)
        print(done.stdout[-3000:])
        log = os.path.join(out, "logs", "supervisor.log")
        if os.path.exists(log):  # how the mission went: its behaviour switches
            print("".join(line for line in open(log) if "] mode " in line))
        check(done.returncode == 0, f"the demo exited with {done.returncode}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        print(json.dumps({k: summary.get(k) for k in ("planner", "final_coverage_percent", "collisions", "distance_m",
                                                       "wall_time_s", "per_semantic")}))
        check(summary["planner"] == args.planner, f"summary names planner {summary['planner']}")
        check(summary["collisions"] == 0, f"{summary['collisions']} collisions")
        check(summary["final_coverage_percent"] >= args.min_coverage,
              f"coverage {summary['final_coverage_percent']} % < {args.min_coverage} %")
        per_semantic = summary["per_semantic"]
        check(isinstance(per_semantic, list), f"per_semantic is {per_semantic!r}, not a list")
        check({s["id"] for s in per_semantic} == semantics,
              f"per_semantic ids {[s['id'] for s in per_semantic]} are not the world's {sorted(semantics)}")
        for s in per_semantic:
            check(s["area_m2"] > 0 and 0 <= s["coverage_percent"] <= 100, f"semantic entry {s}")
        if args.planner == "swap":
            # A mission that ends early with a semantic below target names why (the residual
            # sweeps are spent and what the planner judged unreachable).
            below = [s for s in summary.get("semantics") or [] if s["mesh_coverage"] < 0.98 and s["phase"] != "detected"]
            reason = summary.get("end_reason") or ""
            ended_early = "nothing left to explore or inspect" in reason
            print(f"end reason: {reason}")
            for s in below if ended_early else []:
                check(f"semantic {s['id']} at" in reason, f"semantic {s['id']} is below target but the end reason "
                                                          f"does not name it: {reason}")
                check(s["residual_sweeps"] >= 1, f"semantic {s['id']} is below target without a residual sweep")
        # Every service fed by the lidar reports its lag behind it (heartbeats, through swapctl export).
        lag = summary.get("sensor_lag_s") or {}
        print(f"sensor lag: {lag}")
        for name in ("swap_mapping", "swap_meshing", "swap_planner"):
            check(name in lag and lag[name]["samples"] > 10 and 0 <= lag[name]["mean"] <= lag[name]["max"],
                  f"no sensor lag of {name} in the report: {lag}")
        # The simulator says where its wall time went, parts within the whole.
        wall = summary.get("sim_wall_s") or {}
        check(wall.get("total", 0) > 0 and all(0 <= v <= wall["total"] + 0.1 for v in wall.values())
              and "waiting_for_swap_mapping" in wall, f"sim_wall_s is {wall}")
        rows = list(csv.DictReader(open(os.path.join(out, "metrics.csv"))))
        check(len(rows) > 10, f"metrics.csv has {len(rows)} rows")
        check(abs(float(rows[-1]["coverage_percent"]) - summary["final_coverage_percent"]) < 0.01,
              "the series' last coverage differs from the summary's")


run(test)
