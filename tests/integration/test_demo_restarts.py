"""`tools/swap demo` outlives the death of any of its services: a small-world mission through
tools/demo.py in which each of the five services (the supervisor and the simulator included) is
SIGKILLed in turn, mid-mission, at a random moment. The demo restarts each, as the units do, and
the mission still completes: exit 0, the restarts in summary.json, at least --min-coverage of
ground truth and no collision.

    test_demo_restarts.py --bin DIR --world W [--seed N]
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import TestFailure, check, run, unique_domain  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--duration", type=float, default=600, help="[s] mission time")
parser.add_argument("--min-coverage", type=float, default=80, help="[%%] final ground-truth coverage")
parser.add_argument("--seed", type=int, default=1, help="of the kill times")
args = parser.parse_args()
SERVICES = ["supervisor", "sim", "mapping", "planner", "meshing"]


def service_pid(name, domain):
    """The pid of swap_<name> running on `domain` (its environment says which), or None."""
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
            if not argv[0].endswith(f"swap_{name}".encode()):
                continue
            with open(f"/proc/{pid}/environ", "rb") as f:
                if f"SWAP_DOMAIN_ID={domain}".encode() in f.read().split(b"\0"):
                    return int(pid)
        except OSError:
            continue
    return None


def wait_for(predicate, timeout, what, demo):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        check(demo.poll() is None, f"the demo ended (exit {demo.returncode}) while waiting for {what}")
        time.sleep(0.2)
    raise TestFailure(f"timed out after {timeout} s waiting for {what}")


def log_text(out, name):
    path = os.path.join(out, "logs", f"{name}.log")
    return open(path, errors="replace").read() if os.path.exists(path) else ""


def test():
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory(prefix="swap-demo-restarts-") as out:
        domain = unique_domain()
        env = dict(os.environ, SWAP_DOMAIN_ID=str(domain), SWAP_FOXGLOVE_PORT="0")
        argv = [sys.executable, os.path.join(ROOT, "tools", "demo.py"), "--world", args.world, "--duration",
                str(args.duration), "--bin", args.bin, "--out", out, "--quiet", "--wall-timeout", "600"]
        print(f"running {' '.join(argv)}", flush=True)
        with open(os.path.join(out, "demo.out"), "w") as demo_out:
            demo = subprocess.Popen(argv, env=env, stdout=demo_out, stderr=subprocess.STDOUT)
            try:
                wait_for(lambda: "mission started" in log_text(out, "supervisor"), 120, "the mission's start", demo)
                for name in SERVICES:
                    time.sleep(rng.uniform(3, 10))
                    pid = service_pid(name, domain)
                    check(pid is not None, f"no running swap_{name} to kill")
                    os.kill(pid, signal.SIGKILL)
                    print(f"SIGKILL swap_{name} (pid {pid}) at {time.monotonic():.1f}", flush=True)
                    # Back: a new process of the service, ready.
                    wait_for(lambda: (service_pid(name, domain) not in (None, pid)
                                      and log_text(out, name).count("] ready") >= 2), 60, f"swap_{name} restarted",
                             demo)
                demo.wait(timeout=900)
            finally:
                if demo.poll() is None:
                    demo.send_signal(signal.SIGTERM)
                    demo.wait(timeout=60)
        print(open(os.path.join(out, "demo.out")).read()[-3000:])
        check(demo.returncode == 0, f"the demo exited with {demo.returncode}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        print(json.dumps({k: summary.get(k) for k in ("final_coverage_percent", "collisions", "service_restarts",
                                                       "restart_events", "end_reason")}))
        check(summary["service_restarts"] == {n: 1 for n in SERVICES},
              f"restarts in summary.json: {summary['service_restarts']}")
        check(all(e["exit_code"] == -signal.SIGKILL for e in summary["restart_events"]),
              f"restart events: {summary['restart_events']}")
        check(summary["collisions"] == 0, f"{summary['collisions']} collisions")
        check(summary["final_coverage_percent"] >= args.min_coverage,
              f"coverage {summary['final_coverage_percent']} % < {args.min_coverage} %")


if __name__ == "__main__":
    run(test)
