"""A full SWAP mission in the small world, every service a separate process over DDS: it ends
with the vehicle home, no collision and the semantic surface inspected. With --kill-planner the
planner is killed (SIGKILL) mid-mission: the vehicle holds, the planner is restarted, and the
mission still completes. With --stall-meshing the ground station's meshing is frozen (SIGSTOP, as
behind a stalled link: its points queue up) from the start until the supervisor, exploration done,
waits for the meshes of the semantics mapping has seen: the mission must still inspect them rather
than fly home. With --secure every process (swapctl export too, as the operator) runs
with DDS-Security on, from a PKI the test makes with tools/pki/swap_pki.py in its own directory."""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, config_copy, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--duration", type=float, default=600)
parser.add_argument("--min-coverage", type=float, required=True, help="[%] ground truth")
parser.add_argument("--kill-planner", action="store_true")
parser.add_argument("--stall-meshing", action="store_true", help="meshing frozen until the supervisor waits for it")
parser.add_argument("--real-time-factor", type=float, default=0, help="simulated s per wall s; 0 = as fast as possible")
parser.add_argument("--min-explored", type=float, default=0, help="[m^3] explored volume at the end")
parser.add_argument("--secure", action="store_true", help="DDS-Security on for every process (SWAP_SECURITY=on)")
parser.add_argument("--pki-tool", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                       "tools", "pki", "swap_pki.py"))
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)


def make_pki(directory):
    """The identities of every process of the mission: robot services, meshing, the operator."""
    table = os.path.join(os.path.dirname(os.path.abspath(args.pki_tool)), "..", "..", "config", "security",
                         "access.yaml")
    steps = [["init", directory] + (["--table", table] if os.path.exists(table) else [])]
    steps += [["issue", n, "--role", "robot", "--dir", directory] for n in ["sim", "mapping", "planner", "supervisor"]]
    steps += [["issue", "meshing", "--role", "ground", "--dir", directory],
              ["issue", "operator", "--role", "operator", "--dir", directory]]
    for step in steps:
        r = subprocess.run([sys.executable, args.pki_tool] + step, capture_output=True, text=True)
        if r.returncode != 0:
            raise TestFailure(f"swap_pki.py {' '.join(step)}: {r.stderr.strip()}")


class SecureDiscoveryRace(Exception):
    """Fast DDS 2.9.1's secure discovery left a pair of participants without data (a race fixed
    upstream later). Seen in CI in about one secure mission in three, in two forms only: a
    heartbeat that never reaches the supervisor, or a mission with nothing mapped."""


ATTEMPTS = 3


def test_again_on_the_race():
    for attempt in range(1, ATTEMPTS + 1):
        try:
            return test()
        except SecureDiscoveryRace as e:
            if attempt == ATTEMPTS:
                raise TestFailure(f"{e}, in {ATTEMPTS} runs: more than Fast DDS's secure discovery race")
            print(f"{e}: Fast DDS 2.9.1's secure discovery race; run {attempt + 1} of {ATTEMPTS}", flush=True)


def test():
    name = "mission" + ("_planner_kill" if args.kill_planner else "") + ("_stall_meshing" if args.stall_meshing else "") \
        + ("_secure" if args.secure else "")
    with ProcessGroup(name, env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        if args.secure:
            make_pki(f"{out}/pki")
            group.env.update({"SWAP_SECURITY": "on", "SWAP_PKI_DIR": f"{out}/pki"})
            group.env.pop("SWAP_IDENTITY", None)  # every process its own default identity
            print(f"DDS-Security on, PKI {out}/pki", flush=True)
        services = {
            "mapping": [b("swap_mapping"), "--world", args.world, "--state-dir", f"{out}/mapping"],
            "meshing": [b("swap_meshing"), "--state-dir", f"{out}/meshing"],
            "planner": [b("swap_planner")],
            "supervisor": [b("swap_supervisor"), "--auto-start", "--duration", str(args.duration)],
        }
        # While the planner restarts, or meshing works off its backlog, the unpaced simulation runs
        # on at several times the wall clock (time does not stop for them), and the hold timeout and
        # the mesh wait are simulated time: these tests are about holding and resuming, waiting and
        # inspecting; the timeouts have their unit tests.
        supervisor_config = {}
        if args.kill_planner:
            supervisor_config["hold_timeout_s"] = 300
        if args.stall_meshing:
            supervisor_config["mesh_wait_s"] = 300
        if supervisor_config:
            services["supervisor"] += ["--config", config_copy(args.bin, "supervisor", out, **supervisor_config)]
        procs = {}
        for n, argv in services.items():
            procs[n] = group.start(n, argv)
            if args.secure:
                # One at a time, as systemd starts units: Fast DDS 2.9.1's secure discovery has a
                # data race (fixed upstream later) that can leave a pair of participants that
                # authenticate at the same moment without data.
                group.wait_for_output(procs[n], "ready", timeout=60)
                time.sleep(0.5)
        for p in procs.values():
            group.wait_for_output(p, "ready", timeout=60)
        if args.stall_meshing:
            procs["meshing"].popen.send_signal(signal.SIGSTOP)  # before the first scan
        sim = group.start("sim", [b("swap_sim"), "--world", args.world, "--duration", str(args.duration + 60),
                                  "--out", f"{out}/sim", "--real-time-factor", str(args.real_time_factor), "--lidar-rate", "2"],
                          exits_by_itself=True)
        t_start = time.monotonic()
        group.wait_for_output(sim, "ready", timeout=60)
        supervisor = procs["supervisor"]
        # Fail fast (the supervisor says what it waits for) rather than at the mission timeout.
        try:
            group.wait_for_output(supervisor, "mission started", timeout=60)
        except TestFailure:
            if args.secure and "automatic start waiting: no heartbeat from" in supervisor.output():
                raise SecureDiscoveryRace("the supervisor never heard a service's heartbeat")
            raise
        if args.kill_planner:
            time.sleep(3)  # well into exploration
            group.kill(procs["planner"])
            group.wait_for_output(supervisor, "swap_planner heartbeat lost", timeout=30)
            time.sleep(2)
            planner = group.start("planner-2", services["planner"])
            group.wait_for_output(planner, "ready", timeout=60)
            group.wait_for_output(supervisor, "swap_planner heartbeat back", timeout=30)
        if args.stall_meshing:
            group.wait_for_output(supervisor, "seen by mapping", timeout=300)
            procs["meshing"].popen.send_signal(signal.SIGCONT)
        group.wait_for_output(supervisor, "mission done", timeout=900)
        wall = time.monotonic() - t_start
        export = group.start("export", [b("swapctl"), "export", f"{out}/report", "--timeout", "20"],
                             exits_by_itself=True)
        group.expect_exit(export, 0, timeout=60)
        if args.secure:
            # Security really was on: a participant without it sees none of the mission.
            insecure = group.start("insecure-status", [b("swapctl"), "status", "--timeout", "2"],
                                   env={"SWAP_SECURITY": "off"}, exits_by_itself=True)
            group.expect_exit(insecure, 1, timeout=30)
        mission = json.load(open(f"{out}/report/mission.json"))
        group.kill(sim, signal.SIGTERM)
        summary = json.load(open(f"{out}/sim/summary.json"))
        print(f"coverage {summary['coverage_percent']:.1f} %, distance {summary['distance_m']:.0f} m, "
              f"collisions {summary['collisions']}, per semantic "
              f"{[(s['id'], round(s['coverage_percent'], 1)) for s in summary['semantics']]}")
        print(supervisor.output().split("mission done")[1].splitlines()[0])
        print(f"explored {mission['explored_volume_m3']:.0f} m3, final mode {mission['mode']}; "
              f"wall time {wall:.1f} s from the simulator's start to mission done"
              + (" (DDS-Security on)" if args.secure else ""))
        if args.secure and mission["explored_volume_m3"] == 0:
            raise SecureDiscoveryRace("no map data reached the planner (explored 0 m3)")
        if mission["explored_volume_m3"] < args.min_explored:
            raise TestFailure(f"explored volume {mission['explored_volume_m3']:.0f} m3 < {args.min_explored} m3")
        if not os.listdir(f"{out}/report/meshes") or not os.path.exists(f"{out}/report/map.bt"):
            raise TestFailure("swapctl export wrote no meshes or no map")
        if summary["collisions"] != 0:
            raise TestFailure(f"{summary['collisions']} collisions")
        if summary["coverage_percent"] < args.min_coverage:
            raise TestFailure(f"coverage {summary['coverage_percent']:.1f} % < {args.min_coverage} %")
        if args.kill_planner and "hold" not in supervisor.output():
            raise TestFailure("the supervisor did not hold while the planner was gone")


run(test_again_on_the_race)
