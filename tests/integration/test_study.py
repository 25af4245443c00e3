"""`tools/swap study` as a user runs it, small: two planners with the level camera, two runs each
of a short small-world mission. Checks: every run's report exists and the aggregate agrees with
them (mean, std, collisions), the table names every group, the plot has a band and a mean line
per group, the HTML page embeds plot and table; a second call keeps the runs (resume) and
--report-only flies nothing; a drift axis flies only its new condition and reports it beside.

    test_study.py --bin DIR --world W
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, run, unique_domain  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--duration", type=float, default=400, help="[s] mission time per run")
args = parser.parse_args()


def study(out, env, *extra):
    argv = [sys.executable, os.path.join(ROOT, "tools", "study.py"), "--bin", args.bin, "--world", args.world,
            "--planners", "swap,gbplanner", "--camera", "level", "--runs", "2", "--duration", str(args.duration),
            "--out", out, "--wall-timeout", "300", *extra]
    print(f"running {' '.join(argv)}", flush=True)
    done = subprocess.run(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=1200)
    print(done.stdout[-4000:])
    check(done.returncode == 0, f"the study exited with {done.returncode}")
    return done.stdout


def show_logs(run_dir):
    """A run without a report: the end of each of its service logs, before the directory goes."""
    logs = os.path.join(run_dir, "logs")
    for name in sorted(os.listdir(logs)) if os.path.isdir(logs) else []:
        with open(os.path.join(logs, name), errors="replace") as f:
            print(f"--- {run_dir}/logs/{name} (end)\n" + "".join(f.readlines()[-15:]), flush=True)


def test():
    with tempfile.TemporaryDirectory(prefix="swap-study-") as out:
        env = dict(os.environ, SWAP_DOMAIN_ID=str(unique_domain()))
        log = study(out, env)
        check("4 to fly" in log, "the study did not plan 4 runs")
        world = os.path.splitext(os.path.basename(args.world))[0]
        for planner, k in [(p, k) for p in ("swap", "gbplanner") for k in (1, 2)]:
            run_dir = os.path.join(out, world, f"{planner}-level", f"run{k}")
            if not os.path.exists(os.path.join(run_dir, "summary.json")):
                show_logs(run_dir)
        doc = json.load(open(os.path.join(out, "study.json")))
        groups = {(g["planner"], g["camera"]): g for g in doc["groups"]}
        check(set(groups) == {("swap", "level"), ("gbplanner", "level")}, f"groups {sorted(groups)}")
        for (planner, camera), g in groups.items():
            finals = []
            collisions = 0
            for k in (1, 2):
                summary = json.load(open(os.path.join(out, world, f"{planner}-{camera}", f"run{k}", "summary.json")))
                check(summary["camera"] == "level" and summary["seed"] == k, f"run {k} of {planner}: {summary}")
                finals.append(summary["final_coverage_percent"])
                collisions += summary["collisions"]
            if planner == "swap":
                # Its own estimate against the truth, per semantic, in every run and the group.
                worst, tours = [], []
                for k in (1, 2):
                    summary = json.load(open(os.path.join(out, world, f"{planner}-{camera}", f"run{k}", "summary.json")))
                    tours.append(summary)
                    errors, truth = summary["estimate_error_points"], {str(t["id"]): t for t in summary["per_semantic"]}
                    check(errors and set(errors) <= set(truth), f"run {k}: estimate errors {errors}")
                    for sem in summary["semantics"]:
                        want = 100 * sem["mesh_coverage"] - truth[str(sem["id"])]["coverage_percent"]
                        check(abs(errors[str(sem["id"])] - want) < 0.051, f"run {k}: semantic {sem['id']}: {errors}")
                    worst.append(summary["estimate_error_worst_points"])
                check(g["estimate_error_worst_points"] == max(worst, key=abs), f"group worst {g} of {worst}")
                # The tours the supervisor scored, and those that ended with a lower share.
                check(g["tours_total"] == sum(t["tours"] for t in tours) > 0, f"tours {g['tours_total']}")
                check(g["negative_gain_tours_total"] == sum(t["negative_gain_tours"] for t in tours),
                      f"negative-gain tours {g['negative_gain_tours_total']}")
                print(f"swap: {g['tours_total']} tours, {g['negative_gain_tours_total']} with a negative gain")
                print(f"swap: own estimate minus truth, worst per run {worst} points")
            check(g["runs"] == 2, f"{planner}: {g['runs']} runs")
            check(abs(g["final_coverage_mean"] - statistics.fmean(finals)) < 1e-9, f"{planner}: mean of {finals}")
            check(abs(g["final_coverage_std"] - statistics.stdev(finals)) < 1e-9, f"{planner}: std of {finals}")
            check(g["collisions_total"] == collisions == 0, f"{planner}: {collisions} collisions")
            check(g["reachable_percent"] and 0 < g["reachable_percent"] <= 100, f"reachable share {g['reachable_percent']}")
            check(g["per_semantic"] and all(v["mean"] is not None for v in g["per_semantic"].values()),
                  f"{planner}: per semantic {g['per_semantic']}")
            band = g["band"]
            check(len(band) > 5 and all(lo <= mean <= hi for _, mean, lo, hi, _ in band), f"{planner}: band")
            # (the summary rounds to two decimals)
            check(abs(band[-1][1] - g["final_coverage_mean"]) < 0.011, f"{planner}: the band does not end at the finals")
            # Scale: the planner's compute time per plan and each service's peak memory, from the runs.
            explore = g["plan_compute_ms"].get("exploration")
            check(explore and 0 <= explore["median"] <= explore["p95"], f"{planner}: plan compute {g['plan_compute_ms']}")
            rss = g["peak_rss_mb"]
            check(all(rss.get(s, 0) > 1 for s in ("mapping", "planner", "supervisor", "meshing", "sim")),
                  f"{planner}: peak memory {rss}")
            onboard = [rss[s] for s in ("mapping", "planner", "supervisor")]  # each the worst run's
            check(max(onboard) < g["onboard_peak_rss_mb"] <= sum(onboard) + 0.5,
                  f"{planner}: onboard {g['onboard_peak_rss_mb']} of {rss}")
            print(f"{planner}: exploration plans {explore['median']} ms median, {explore['p95']} ms p95; "
                  f"peak memory {rss} MB")
        check(groups[("swap", "level")]["final_coverage_mean"] > groups[("gbplanner", "level")]["final_coverage_mean"],
              "SWAP does not inspect more than GBPlanner")
        table = open(os.path.join(out, "table.md")).read()
        for planner in ("swap", "gbplanner"):
            check(f"| {world} | {planner} | level | 2 |" in table, f"table has no row for {planner}:\n{table}")
        check("Scale (planner compute per plan" in table, f"table has no scale section:\n{table}")
        svg = open(os.path.join(out, f"coverage-{world}.svg")).read()
        check(svg.count("<polygon") == 2 and svg.count("<polyline") == 2, "the plot lacks a band or a line per group")
        page = open(os.path.join(out, "index.html")).read()
        check("<svg" in page and "<table" in page, "index.html lacks the plot or the table")

        # Resume: nothing is flown again; --report-only rebuilds the same aggregate.
        log = study(out, env)
        check("0 to fly" in log, "a second call flew the runs again")
        study(out, env, "--report-only")
        again = json.load(open(os.path.join(out, "study.json")))
        check(again["groups"] == doc["groups"], "--report-only changed the aggregate")

        # A degradation axis: the nominal run is kept, the drifted one flown and reported beside it.
        log = study(out, env, "--planners", "swap", "--runs", "1", "--odometry-drift", "0,1")
        check("1 to fly" in log, "the drift axis did not fly exactly its one new run")
        drifted = json.load(open(os.path.join(out, world, "swap-level-drift1", "run1", "summary.json")))
        sim = json.load(open(os.path.join(out, world, "swap-level-drift1", "run1", "sim", "summary.json")))
        check(sim["odometry"]["position_error_m"] > 0 and sim["odometry"]["distance_m"] > 10,
              f"the drifted run's pose estimate did not drift: {sim.get('odometry')}")
        axis = {g["planner"]: g for g in json.load(open(os.path.join(out, "study.json")))["groups"]}
        check(set(axis) == {"swap", "swap (drift 1 %)"}, f"groups {sorted(axis)}")
        check(axis["swap (drift 1 %)"]["run_finals"] == [drifted["final_coverage_percent"]], "the drifted group's run")
        check(f"| {world} | swap (drift 1 %) | level | 1 |" in open(os.path.join(out, "table.md")).read(),
              "the table has no row for the drifted condition")
        print(f"drift 1 %: {sim['odometry']['position_error_m']:.2f} m over {sim['odometry']['distance_m']:.0f} m, "
              f"coverage {drifted['final_coverage_percent']:.1f} %, {drifted['collisions']} collisions")


run(test)
