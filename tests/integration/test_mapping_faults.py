"""Mapping fault tests over real processes:
1. a map replica killed with SIGKILL and restarted mid-stream follows the live updates within
   seconds (swap_mapping sends a snapshot when a replica matches, not a period later) and ends
   equal to the source map;
2. swap_mapping killed with SIGKILL restores exactly the map it last persisted.
On the way, swap_mapping's heap: huge pages by default (core/heap.hpp), ordinary ones when the
environment opts out."""
import argparse
import os
import shutil
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--config", required=True, help="config/mapping.yaml")
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)


def fast_config(tmp):
    """The shipped config with persistence every second, and periodic snapshots too rare (60 s) to
    be what lets a late replica catch up."""
    lines = []
    for line in open(args.config):
        key = line.split(":")[0]
        if key == "persist_period_s":
            line = "persist_period_s: 1\n"
        elif key == "snapshot_period_s":
            line = "snapshot_period_s: 60\n"
        lines.append(line)
    path = os.path.join(tmp, "mapping.yaml")
    open(path, "w").writelines(lines)
    return path


def compare(group, a, c, what):
    probe = group.start(f"compare-{what}", [b("swap_map_probe"), "compare", a, c], exits_by_itself=True)
    group.expect_exit(probe, 0, timeout=60)
    print(f"{what}: {probe.output().strip()}")


def thp_mode():
    try:
        line = open("/sys/kernel/mm/transparent_hugepage/enabled").read()
    except OSError:
        return ""
    return line[line.find("[") + 1:line.find("]")] if "[" in line else ""


def check_heap(proc, opted_out):
    """The service says which heap it runs on, and a re-executed one kept its process id and name."""
    mode, out = thp_mode(), proc.output()
    environ = open(f"/proc/{proc.popen.pid}/environ", "rb").read().decode(errors="replace")
    name = open(f"/proc/{proc.popen.pid}/comm").read().strip()
    if name != "swap_mapping":
        raise TestFailure(f"{proc.name}: process {proc.popen.pid} is named '{name}', not swap_mapping")
    if mode == "madvise" and not opted_out:
        if "heap on huge pages (GLIBC_TUNABLES glibc.malloc.hugetlb=1)" not in out:
            raise TestFailure(f"{proc.name}: no huge-page heap in its log")
        if "glibc.malloc.hugetlb=1" not in environ:
            raise TestFailure(f"{proc.name}: process {proc.popen.pid} does not run with the tunable")
    elif mode == "madvise":
        if "heap on ordinary pages" not in out:
            raise TestFailure(f"{proc.name}: opted out of huge pages but its log does not say so")
    print(f"{proc.name}: transparent_hugepage mode '{mode}', heap checked")


def test():
    with ProcessGroup("mapping_faults") as group:
        tmp = group.dir
        config = fast_config(tmp)
        state = os.path.join(tmp, "state")
        mapping = group.start("mapping", [b("swap_mapping"), "--config", config, "--world", args.world,
                                          "--state-dir", state, "--export-bt", os.path.join(tmp, "source.bt")],
                              env={"SWAP_CLOCK": "sim"})
        group.wait_for_output(mapping, "ready", timeout=30)
        check_heap(mapping, opted_out=False)
        replica_file = os.path.join(tmp, "replica.swapmap")
        replica = group.start("replica-1", [b("swap_map_probe"), "replica", "--out", replica_file])
        group.wait_for_output(replica, "replica ready")
        sim = group.start("sim", [b("swap_sim"), "--world", args.world, "--real-time-factor", "2",
                                  "--lidar-rate", "5"])
        group.wait_for_output(sim, "ready", timeout=60)
        driver = group.start("driver", [b("swap_sim_driver"), "--goal", "-4.5,2.5,2.0", "--timeout", "60"],
                             exits_by_itself=True)
        time.sleep(2.5)
        group.kill(replica)  # SIGKILL mid-stream
        replica = group.start("replica-2", [b("swap_map_probe"), "replica", "--out", replica_file])
        group.wait_for_output(replica, "replica ready")
        joined = time.monotonic()
        group.wait_for_output(replica, "following updates", timeout=20)
        print(f"the restarted replica follows the live updates {time.monotonic() - joined:.1f} s after it started")
        group.expect_exit(driver, 0, timeout=90)
        group.kill(sim, signal.SIGTERM)
        time.sleep(3)  # the last updates reach it
        group.kill(replica, signal.SIGTERM)
        group.kill(mapping, signal.SIGTERM)
        compare(group, replica_file, os.path.join(tmp, "source.bt"), "replica after SIGKILL and restart")

        # Phase 2: SIGKILL the service mid-stream, restart it, compare with what it had persisted.
        mapping = group.start("mapping-2", [b("swap_mapping"), "--config", config, "--world", args.world,
                                            "--state-dir", state],
                              env={"SWAP_CLOCK": "sim", "GLIBC_TUNABLES": "glibc.malloc.hugetlb=0"})
        group.wait_for_output(mapping, "ready", timeout=30)
        check_heap(mapping, opted_out=True)
        if "restored map" not in mapping.output():
            raise TestFailure("the restarted service did not restore its map")
        sim = group.start("sim-2", [b("swap_sim"), "--world", args.world, "--real-time-factor", "2",
                                    "--lidar-rate", "5"])
        group.wait_for_output(sim, "ready", timeout=60)
        driver = group.start("driver-2", [b("swap_sim_driver"), "--goal", "-4.5,-3.5,2.5", "--timeout", "60"],
                             exits_by_itself=True)
        time.sleep(3)
        group.kill(mapping)  # SIGKILL
        persisted = os.path.join(tmp, "persisted.swapmap")
        shutil.copy(os.path.join(state, "map.swapmap"), persisted)
        group.kill(sim, signal.SIGTERM)
        group.kill(driver, signal.SIGTERM)
        mapping = group.start("mapping-3", [b("swap_mapping"), "--config", config, "--world", args.world,
                                            "--state-dir", state, "--export-bt", os.path.join(tmp, "restored.bt")],
                              env={"SWAP_CLOCK": "sim"})
        group.wait_for_output(mapping, "ready", timeout=30)
        replica = group.start("replica-3", [b("swap_map_probe"), "replica", "--out",
                                            os.path.join(tmp, "replica3.swapmap")])
        group.wait_for_output(replica, "replica ready")
        group.wait_for_output(replica, "snapshot received", timeout=60)
        time.sleep(2)
        group.kill(replica, signal.SIGTERM)
        group.kill(mapping, signal.SIGTERM)
        compare(group, persisted, os.path.join(tmp, "restored.bt"), "service restored after SIGKILL")
        compare(group, persisted, os.path.join(tmp, "replica3.swapmap"), "replica of the restored service")


run(test)
