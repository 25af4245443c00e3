"""A service stops at start with exit code 2 and one line naming the key for: malformed YAML,
an unknown key, a missing key, an out-of-range value, a bad command-line option, an unknown
range sensor or a bad sensor file (the services that read it), and an environment without SWAP_SECURITY (a lost /etc/swap/swap.env must not give unsecured services)."""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import TestFailure, run, unique_domain  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--service", required=True, help="service executable (prefix args with @)")
parser.add_argument("--service-args", default="", help="arguments before --config")
parser.add_argument("--valid", required=True, help="a valid config file of the service")
args = parser.parse_args()

with open(args.valid) as f:
    VALID = f.read()
TOP_LEVEL = [line for line in VALID.splitlines()
             if line and not line.startswith("#") and ":" in line and not line.startswith(" ")]
FIRST_KEY = TOP_LEVEL[0].split(":")[0]


def numeric(line):
    try:
        float(line.split(":", 1)[1].split("#")[0])
        return True
    except ValueError:
        return False


NUMERIC_KEY = next(line.split(":")[0] for line in TOP_LEVEL if numeric(line))


def run_with(config_text, extra=(), unset=()):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(config_text)
        path = f.name
    env = dict(os.environ, SWAP_DOMAIN_ID=str(unique_domain()))
    for key in unset:
        env.pop(key, None)
    cmd = [args.service] + args.service_args.split() + ["--config", path] + list(extra)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=env)
    os.unlink(path)
    return p, path


def expect_refused(name, config_text, must_contain, extra=(), unset=()):
    p, path = run_with(config_text, extra, unset)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    config_lines = [l for l in lines if must_contain in l]
    print(f"{name}: exit {p.returncode}: {config_lines[:1]}")
    if p.returncode != 2:
        raise TestFailure(f"{name}: expected exit code 2, got {p.returncode}\n{p.stdout}\n{p.stderr}")
    if len(config_lines) != 1:
        raise TestFailure(f"{name}: expected one line containing {must_contain!r} in stderr, got:\n{p.stderr}")


def test():
    expect_refused("malformed", VALID + "\nbroken: [1, 2\n", "malformed YAML")
    expect_refused("unknown key", VALID + "\nvoxel_sise: 0.2\n", "key 'voxel_sise': unknown key")
    missing = "\n".join(l for l in VALID.splitlines() if not l.startswith(FIRST_KEY + ":"))
    expect_refused("missing key", missing, f"key '{FIRST_KEY}': missing")
    out_of_range = "\n".join((NUMERIC_KEY + ": -1000000000000") if l.startswith(NUMERIC_KEY + ":") else l
                             for l in VALID.splitlines())
    expect_refused("out of range", out_of_range, f"key '{NUMERIC_KEY}': must be in")
    expect_refused("bad option", VALID, "--domain: Value 999 not in range", extra=["--domain", "999"])
    expect_refused("no SWAP_SECURITY", VALID, "key 'SWAP_SECURITY': is not set", unset=["SWAP_SECURITY"])
    if any(line.startswith("sensor:") for line in TOP_LEVEL):  # a service that reads the range sensor
        expect_refused("unknown sensor", VALID, "key 'sensor': 'vlp-61' is neither a preset", extra=["--sensor", "vlp-61"])
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write("name: mine\npattern: spinning\nhorizontal_fov_deg: 360\nelevation_deg: [-15, 15]\n"
                    "channels: 0\ncolumns: 1024\nrange_m: [0.3, 50]\nrate_hz: 10\n")
        expect_refused("bad sensor file", VALID, f"{f.name}: key 'channels': must be in", extra=["--sensor", f.name])
        os.unlink(f.name)


run(test)
