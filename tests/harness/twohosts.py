"""A robot and a ground station on two "hosts": two Linux network namespaces joined by a veth
pair, each end with an address of the test's own (10.<net>.<tag>.1 robot, .2 ground; nothing
outside the namespaces is ever addressed). Needs root.

    with TwoHosts("two_hosts", net=213) as hosts:
        group.start("mapping", hosts.robot([b("swap_mapping"), ...]))   # swap_robot profile, peer = ground
        group.start("meshing", hosts.ground([b("swap_meshing"), ...]))  # swap_ground profile, peer = robot
        hosts.link(False)  # cut the link (ip link set ... down), hosts.link(True) to restore
"""
import os
import subprocess

from swaptest import TestFailure


def sh(*argv):
    r = subprocess.run(list(argv), capture_output=True, text=True)
    if r.returncode != 0:
        raise TestFailure(f"{' '.join(argv)}: {r.stderr.strip()}")


class TwoHosts:
    def __init__(self, name, net):
        tag = os.getpid() % 200
        self.robot_ns, self.ground_ns = f"{name}-r-{os.getpid()}", f"{name}-g-{os.getpid()}"
        self.robot_if, self.ground_if = f"{name[:6]}r{tag}", f"{name[:6]}g{tag}"
        self.robot_ip, self.ground_ip = f"10.{net}.{tag}.1", f"10.{net}.{tag}.2"

    def __enter__(self):
        if os.geteuid() != 0:
            raise TestFailure("two hosts need root (ip netns, veth)")
        self._remove()
        sh("ip", "netns", "add", self.robot_ns)
        sh("ip", "netns", "add", self.ground_ns)
        sh("ip", "link", "add", self.robot_if, "type", "veth", "peer", "name", self.ground_if)
        sh("ip", "link", "set", self.robot_if, "netns", self.robot_ns)
        sh("ip", "link", "set", self.ground_if, "netns", self.ground_ns)
        for ns, ifname, ip in [(self.robot_ns, self.robot_if, self.robot_ip),
                               (self.ground_ns, self.ground_if, self.ground_ip)]:
            sh("ip", "-n", ns, "addr", "add", f"{ip}/24", "dev", ifname)
            sh("ip", "-n", ns, "link", "set", ifname, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")
        return self

    def __exit__(self, *exc):
        self._remove()
        return False

    def _remove(self):
        for ns in [self.robot_ns, self.ground_ns]:
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)

    @staticmethod
    def _on(ns, profile, peer, argv):
        return ["ip", "netns", "exec", ns, "env", f"SWAP_DDS_PARTICIPANT={profile}", f"SWAP_DDS_PEERS={peer}"] + argv

    def robot(self, argv):
        """argv run on the robot: its namespace, the swap_robot profile, the ground as peer."""
        return self._on(self.robot_ns, "swap_robot", self.ground_ip, argv)

    def ground(self, argv):
        """argv run on the ground station: its namespace, the swap_ground profile, the robot as peer."""
        return self._on(self.ground_ns, "swap_ground", self.robot_ip, argv)

    def link(self, up):
        sh("ip", "-n", self.robot_ns, "link", "set", self.robot_if, "up" if up else "down")
