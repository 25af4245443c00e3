"""Each service reads its own private key and no other, with every service running as the one
user (shared memory needs it), as the systemd units run them (deploy/systemd): the keys are
root-only in the PKI directory (`swap_pki.py export --group`), and each service gets its own as a
credential in a mount namespace of its own (LoadCredential=: systemd mounts a tmpfs over
/run/credentials holding only the unit's directory), in a user namespace that maps only its user
(PrivateUsers=), unprivileged and with no_new_privs (NoNewPrivileges=). Here root sets up the same
with unshare and setpriv, user nobody standing in for `swap`.

Shown, with real secure services (mapping, planner, supervisor) in three such sandboxes:
- they run secure with their credential as key and hear each other (heartbeats listed by
  `swapctl status`), shared memory included (segments in /dev/shm owned by the services' user);
- from inside mapping's namespaces, as its user: its own key reads; the planner's and the
  supervisor's keys in the PKI directory, the planner's credential through /proc/PID/root, and
  the planner's /proc/PID/environ and /proc/PID/mem are all refused; /run/credentials holds
  mapping's directory alone."""
import argparse
import grp
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, make_pki, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--pki-tool", required=True)
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)

USER = 65534  # nobody: the services' one user, as `swap` is on a host
GROUP = grp.getgrgid(65534).gr_name
CREDENTIALS = "/run/credentials"

# Root prepares the unit's credential in a private mount namespace, then the service runs as
# the unprivileged user in a user namespace mapping only that user: LoadCredential=,
# NoNewPrivileges=, PrivateUsers= of the units. /dev/shm is one directory for all of them, fresh
# as after a boot: the host's holds segment files other (root) test processes left behind, which
# a process of another user cannot open (Fast DDS 2.9.1 then loses that shared-memory port).
SANDBOX = f"""set -e
unit=$1; identity=$2; key=$3; shm=$4; shift 4
mount --bind "$shm" /dev/shm
mount -t tmpfs -o mode=0755,size=1m tmpfs {CREDENTIALS}
dir={CREDENTIALS}/$unit
mkdir -m 0500 "$dir"
cp "$key" "$dir/$identity.key"
chmod 0400 "$dir/$identity.key"
chown -R {USER}:{USER} "$dir"
export CREDENTIALS_DIRECTORY="$dir"
exec setpriv --reuid={USER} --regid={USER} --clear-groups --no-new-privs unshare --user --map-current-user -- "$@"
"""


def pki(*argv):
    r = subprocess.run([sys.executable, args.pki_tool] + list(argv), capture_output=True, text=True)
    if r.returncode != 0:
        raise TestFailure(f"swap_pki.py {' '.join(argv)}: {r.stderr.strip()}")


def test():
    if os.geteuid() != 0:
        raise TestFailure("needs root (mount namespaces, setpriv), as CI and the services' host have")
    os.makedirs(CREDENTIALS, exist_ok=True)  # systemd's; the sandboxes mount over it
    with ProcessGroup("key_isolation") as group:
        out = group.dir
        os.chmod(out, 0o755)  # the services' user reaches the PKI and its state directory
        made, host = f"{out}/pki-admin", f"{out}/pki"
        make_pki(made, [("mapping", "robot"), ("planner", "robot"), ("supervisor", "robot"), ("operator", "operator")],
                 tool=args.pki_tool)
        pki("export", made, host, "mapping", "planner", "supervisor", "operator", "--group", GROUP)
        key = lambda identity: f"{host}/identities/{identity}/key.pem"
        for identity in ["mapping", "planner", "supervisor"]:
            st = os.stat(key(identity))
            if st.st_uid != 0 or st.st_mode & 0o077:
                raise TestFailure(f"{key(identity)} is not root-only: uid {st.st_uid}, mode {oct(st.st_mode & 0o777)}")
        group.env.update({"SWAP_SECURITY": "on", "SWAP_PKI_DIR": host})
        state = f"{out}/mapping-state"
        os.makedirs(state)
        os.chown(state, USER, USER)
        services = {
            "mapping": [b("swap_mapping"), "--world", args.world, "--state-dir", state],
            "planner": [b("swap_planner")],
            "supervisor": [b("swap_supervisor")],
        }
        shm = f"{out}/shm"
        os.makedirs(shm)
        os.chmod(shm, 0o1777)

        def sandboxed(unit, identity, argv):
            return ["unshare", "--mount", "--propagation", "private", "--", "sh", "-c", SANDBOX, "sh", unit, identity,
                    key(identity), shm] + argv
        procs = {}
        for name, argv in services.items():
            procs[name] = group.start(name, sandboxed(f"swap-{name}.service", name, argv))
        for name, p in procs.items():
            group.wait_for_output(p, "ready", timeout=60)
            credential = f"key {CREDENTIALS}/swap-{name}.service/{name}.key"
            if credential not in p.output():
                raise TestFailure(f"swap_{name} does not use its credential ('{credential}' not in its log)")

        # They work together: each hears the other two (Heartbeat.heard), as swapctl shows it.
        reads = []

        def hears_all():
            # As the user too (a root participant's segments are closed to the services): what
            # `systemd-run --uid=swap -p LoadCredential=operator.key:... swapctl` does (deploy/README.md).
            argv = sandboxed("swapctl.service", "operator", [b("swapctl"), "status", "--timeout", "30"])
            reads.append(subprocess.run(argv, capture_output=True, text=True,
                                        env=dict(group.env, SWAP_IDENTITY="operator"), timeout=90))
            return reads[-1].returncode == 0 and text_hears_all(reads[-1].stdout)
        try:
            group.wait_until(hears_all, 90, "swapctl status showing every service hearing the other two")
        except TestFailure:
            print(f"last swapctl status (exit {reads[-1].returncode}):\n{reads[-1].stdout}{reads[-1].stderr}", flush=True)
            raise
        print("\n".join(l for l in reads[-1].stdout.splitlines() if l.startswith(("service", "  hears", "  DDS"))),
              flush=True)
        segments = [f for f in os.listdir(shm) if f.startswith("fastrtps_") and os.stat(f"{shm}/{f}").st_uid == USER]
        if not segments:
            raise TestFailure("no shared-memory segment of the services' user in /dev/shm: shared memory unused")
        print(f"shared memory: {len(segments)} Fast DDS files in /dev/shm, all the services' user's", flush=True)

        # A compromised mapping process: its namespaces, its user.
        mapping, planner = procs["mapping"].popen.pid, procs["planner"].popen.pid
        inside = ["nsenter", "-t", str(mapping), "-m", "-U", "-S", str(USER), "-G", str(USER), "--"]

        def attempt(what, path, must_read=False):
            r = subprocess.run(inside + ["head", "-c", "16", path], capture_output=True, timeout=30)
            if must_read and r.returncode != 0:
                raise TestFailure(f"mapping cannot read {what} ({path}): {r.stderr.decode().strip()}; the check is void")
            if not must_read and (r.returncode == 0 or b"Permission denied" not in r.stderr):
                raise TestFailure(f"mapping's sandbox read {what} ({path}): exit {r.returncode} "
                                  f"{(r.stdout or r.stderr).decode(errors='replace').strip()[:80]}")
            print(f"{what}: {'read' if must_read else 'refused: ' + r.stderr.decode().strip()}", flush=True)

        attempt("its own credential", f"{CREDENTIALS}/swap-mapping.service/mapping.key", must_read=True)
        attempt("the planner's key in the PKI directory", key("planner"))
        attempt("the supervisor's key in the PKI directory", key("supervisor"))
        attempt("the planner's credential through /proc/PID/root",
                f"/proc/{planner}/root{CREDENTIALS}/swap-planner.service/planner.key")
        attempt("the planner's environment", f"/proc/{planner}/environ")
        attempt("the planner's memory", f"/proc/{planner}/mem")
        r = subprocess.run(inside + ["ls", CREDENTIALS], capture_output=True, text=True, timeout=30)
        if r.stdout.split() != ["swap-mapping.service"]:
            raise TestFailure(f"mapping sees credentials {r.stdout.split()} (expected its own alone)")
        print(f"{CREDENTIALS} in mapping's sandbox: {r.stdout.split()}", flush=True)


def text_hears_all(text):
    services = ["swap_mapping", "swap_planner", "swap_supervisor"]
    blocks = re.split(r"^service ", text, flags=re.M)[1:]
    heard = {}
    for block in blocks:
        name = block.split()[0]
        m = re.search(r"^  hears (.*)$", block, re.M)
        heard[name] = set(m.group(1).split(", ")) if m else set()
    return all(set(services) - {s} <= heard.get(s, set()) for s in services)


run(test)
