"""Real scanned clouds mesh at any sensible leaf, through the offline mesher as a user runs it.
The scans are CGAL's (Debian's libcgal-demo, data.tar.gz): the hippo figurine (6104 points) and
the oni statue (1435 points). The hippo is also scaled to a 25 cm object (point spacing a few
millimetres) and written as .xyz. Each is meshed at a leaf well above, near and well below its
point spacing; at every leaf the mesh must be a surface (faces about twice the vertices, few
boundary edges), and the finest leaf must not lose the surface that the spacing-sized leaf found:
the reconstruction follows the cloud's own spacing (AfsrParams::max_edge_spacing_factor).
Scans with normals as CGAL writes them (kitten.xyz, 5210 points, and oni.pwn: x y z nx ny nz)
mesh at their spacing oriented by the file's normals."""
import argparse
import json
import os
import struct
import subprocess
import sys
import tarfile
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import TestFailure, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--data", default="/usr/share/doc/libcgal-dev/data.tar.gz", help="CGAL's data (libcgal-demo)")
args = parser.parse_args()


def extract(tmp, names):
    if not os.path.exists(args.data):
        raise TestFailure(f"{args.data} is missing: install libcgal-demo (tools/swap deps does)")
    with tarfile.open(args.data) as tar:
        for name in names:
            member = tar.getmember(f"data/points_3/{name}")
            member.name = name
            tar.extract(member, tmp)
    return [os.path.join(tmp, n) for n in names]


def ply_points(path):
    """x y z of a binary little-endian PLY of doubles (CGAL's point files)."""
    data = open(path, "rb").read()
    header, body = data.split(b"end_header\n", 1)
    lines = header.decode().splitlines()
    count = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
    props = [l for l in lines if l.startswith("property")]
    if not all(p.split()[1] == "double" for p in props) or "binary_little_endian" not in header.decode():
        raise TestFailure(f"{path}: not the binary double PLY expected")
    step = 8 * len(props)
    return [struct.unpack_from("<3d", body, i * step) for i in range(count)]


def mesh(cloud, leaf, out):
    result = subprocess.run([os.path.join(args.bin, "swap_meshing"), "--cloud", cloud, "--out", out, "--leaf",
                             str(leaf)], capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        raise TestFailure(f"{os.path.basename(cloud)} at leaf {leaf}: exit {result.returncode}: {result.stderr.strip()}")
    with open(out[:-4] + ".holes.json") as f:
        report = json.load(f)
    report["log"] = result.stdout + result.stderr
    edges = 1.5 * report["faces"]
    share = report["boundary_edge_count"] / edges
    print(f"{os.path.basename(cloud)} leaf {leaf:g}: {report['subsampled_points']} points (spacing "
          f"{report['point_spacing_m']:.4g} m, edge bound {report['edge_bound_m']:.4g} m), {report['faces']} faces, "
          f"{100 * share:.1f} % boundary edges, {len(report['holes'])} holes, status {report['status']}")
    if report["status"] != "ok" or report["faces"] < 1.5 * report["vertices"] or share > 0.15:
        raise TestFailure(f"{os.path.basename(cloud)} at leaf {leaf}: not a surface")
    return report


def test():
    with tempfile.TemporaryDirectory(prefix="swap-real-scan-") as tmp:
        hippo, oni, kitten, oni_pwn = extract(tmp, ["hippo1.ply", "oni.ply", "kitten.xyz", "oni.pwn"])
        small = os.path.join(tmp, "hippo_25cm.xyz")
        with open(small, "w") as f:
            for x, y, z in ply_points(hippo):
                f.write(f"{0.25 * x:.7f} {0.25 * y:.7f} {0.25 * z:.7f}\n")
        for cloud in (hippo, oni, small):
            spacing = mesh(cloud, 1e-6, os.path.join(tmp, "probe.ply"))["point_spacing_m"]  # no subsampling
            near = mesh(cloud, spacing, os.path.join(tmp, "near.ply"))
            mesh(cloud, 3 * spacing, os.path.join(tmp, "coarse.ply"))
            fine = mesh(cloud, spacing / 3, os.path.join(tmp, "fine.ply"))
            if fine["surface_area_m2"] < 0.9 * near["surface_area_m2"]:
                raise TestFailure(f"{os.path.basename(cloud)}: the fine leaf meshes {fine['surface_area_m2']:.4g} m^2, "
                                  f"less than 90 % of the {near['surface_area_m2']:.4g} m^2 at the spacing")
        for cloud in (kitten, oni_pwn):
            spacing = mesh(cloud, 1e-6, os.path.join(tmp, "probe.ply"))["point_spacing_m"]
            near = mesh(cloud, spacing, os.path.join(tmp, "near.ply"))
            if "oriented by the file's normals" not in near["log"]:
                raise TestFailure(f"{os.path.basename(cloud)}: its normals were not used: {near['log'].strip()}")


run(test)
