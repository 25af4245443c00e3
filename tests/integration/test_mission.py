"""A full SWAP mission in the small world, every service a separate process over DDS: it ends
with the vehicle home, no collision and the semantic surface inspected. With --kill-planner the
planner is killed (SIGKILL) mid-mission: the vehicle holds, the planner is restarted, and the
mission still completes. With --stall-meshing the ground station's meshing is frozen (SIGSTOP, as
behind a stalled link: its points queue up) from the start until the supervisor, exploration done,
waits for the meshes of the semantics mapping has seen: the mission must still inspect them rather
than fly home. With --secure every process (swapctl export too, as the operator) runs
with DDS-Security on, from a PKI the test makes with tools/pki/swap_pki.py in its own directory; the services start
all at once, and what Fast DDS 2.9.1's secure discovery race leaves silent they heal themselves
(dds/peer_watch.hpp; counted from their logs, never retried here). With --deaf-peer a peer deaf to
the planner makes it restart its participant mid-mission. --missions N runs N in a row."""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, config_copy, make_pki, run, secure_env  # noqa: E402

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
parser.add_argument("--deaf-peer", action="store_true",
                    help="with --secure: a peer deaf to the planner for 25 s; the planner must heal itself")
parser.add_argument("--missions", type=int, default=1, help="this many missions in a row, each a new set of processes")
parser.add_argument("--pki-tool", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                       "tools", "pki", "swap_pki.py"))
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)


HEAL = re.compile(r"self-heal (\d+): (.*): restarting")
HEALED = re.compile(r"self-heal (\d+): healed, .* ([0-9.]+) s after the silence began")


def heals(procs):
    """What the services' self-healing did (dds/peer_watch.hpp): (restarts, seconds to heal)."""
    restarts, took = [], []
    for name, p in procs.items():
        text = p.output()
        restarts += [f"{name}: {m.group(2)}" for m in HEAL.finditer(text)]
        took += [float(m.group(2)) for m in HEALED.finditer(text)]
    return restarts, took


def missions():
    """--missions N in a row, each complete, no retry; the self-healing counted."""
    total, times = 0, []
    for i in range(1, args.missions + 1):
        restarts, took = test(f"_{i}" if args.missions > 1 else "")
        total += len(restarts)
        times += took
        print(f"mission {i} of {args.missions}: complete, {len(restarts)} self-heal restart(s)"
              + "".join(f"\n  {r}" for r in restarts), flush=True)
    if args.secure:
        print(f"self-healing: {total} restart(s) in {args.missions} mission(s)"
              + (f", healed after {', '.join(f'{t:.1f}' for t in times)} s" if times else ""), flush=True)


def test(suffix=""):
    name = "mission" + ("_planner_kill" if args.kill_planner else "") + ("_stall_meshing" if args.stall_meshing else "") \
        + ("_secure" if args.secure else "") + suffix
    with ProcessGroup(name, env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        if args.secure:
            make_pki(f"{out}/pki", tool=args.pki_tool)
            group.env.update(secure_env(f"{out}/pki"))
            group.env.pop("SWAP_IDENTITY", None)  # every process its own default identity
            print(f"DDS-Security on, PKI {out}/pki", flush=True)
        services = {
            "mapping": [b("swap_mapping"), "--world", args.world, "--state-dir", f"{out}/mapping"],
            "meshing": [b("swap_meshing"), "--state-dir", f"{out}/meshing"],
            "planner": [b("swap_planner")],
            "supervisor": [b("swap_supervisor"), "--auto-start", "--duration", str(args.duration)],
        }
        if args.secure:
            # As deployed: a service that restarts its participant (self-heal) resumes its state.
            services["supervisor"] += ["--state-dir", f"{out}/supervisor"]
        # While the planner restarts, or meshing works off its backlog, the unpaced simulation runs
        # on at several times the wall clock (time does not stop for them), and the hold timeout and
        # the mesh wait are simulated time: these tests are about holding and resuming, waiting and
        # inspecting; the timeouts have their unit tests.
        # Likewise a pair that Fast DDS 2.9.1's secure discovery race left silent heals within
        # about 17 s of wall time (15 s grace), a minute or more of unpaced simulated time: on a
        # robot those are seconds of a 30 s mesh wait, a 10 s hold or a 30 s map wait.
        supervisor_config = {}
        if args.kill_planner or args.secure:
            supervisor_config["hold_timeout_s"] = 300
        if args.stall_meshing or args.secure:
            supervisor_config["mesh_wait_s"] = 300
        if args.secure:
            supervisor_config["map_not_ready_timeout_s"] = 300
        if supervisor_config:
            services["supervisor"] += ["--config", config_copy(args.bin, "supervisor", out, **supervisor_config)]
        # All at once, as systemd starts a target's units: under DDS-Security Fast DDS 2.9.1's
        # discovery race is most likely then, and the services heal it themselves.
        procs = {n: group.start(n, argv) for n, argv in services.items()}
        for p in procs.values():
            group.wait_for_output(p, "ready", timeout=60)
        if args.stall_meshing:
            procs["meshing"].popen.send_signal(signal.SIGSTOP)  # before the first scan
        sim = group.start("sim", [b("swap_sim"), "--world", args.world, "--duration", str(args.duration + 60),
                                  "--out", f"{out}/sim", "--real-time-factor", str(args.real_time_factor), "--lidar-rate", "2"]
                          + (["--state-dir", f"{out}/sim-state"] if args.secure else []),
                          exits_by_itself=True)
        procs["sim"] = sim
        t_start = time.monotonic()
        group.wait_for_output(sim, "ready", timeout=60)
        supervisor = procs["supervisor"]
        # Fail fast (the supervisor says what it waits for) rather than at the mission timeout;
        # under security a silent pair heals within a minute (15 s grace, then 30 s).
        group.wait_for_output(supervisor, "mission started", timeout=120 if args.secure else 60)
        if args.deaf_peer:
            # Beats as swap_foxglove (a service the mission does not need), hearing every
            # service but the planner: to the planner, a pair the race left silent.
            deaf = group.start("deaf-peer", [b("swap_hostile_peer"), "--beat-as", "swap_foxglove", "--seconds", "25",
                                             "--hears", "swap_mapping,swap_meshing,swap_sim,swap_supervisor"],
                               env={"SWAP_IDENTITY": "foxglove"}, exits_by_itself=True)
            group.wait_for_output(procs["planner"], "self-heal 1: swap_foxglove hears", timeout=60)
            # The same process (same pid: it re-executed itself) ready again with a new participant.
            group.wait_until(lambda: "ready" in procs["planner"].output().split("self-heal 1:")[-1], 60,
                             "the planner ready again after its self-heal")
            group.expect_exit(deaf, 0, timeout=60)
            group.wait_for_output(procs["planner"], "self-heal 1: healed", timeout=60)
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
        # Under security the operator's tool may meet the discovery race too: it tries new
        # participants (10, then 20 s each) within its timeout.
        export = group.start("export", [b("swapctl"), "export", f"{out}/report", "--timeout",
                                        "60" if args.secure else "20"], exits_by_itself=True)
        group.expect_exit(export, 0, timeout=120)
        if not os.path.exists(f"{out}/report/mission.json"):
            raise TestFailure("swapctl export heard no mission status: " + export.output().strip())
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
        return heals(procs)


run(missions)
