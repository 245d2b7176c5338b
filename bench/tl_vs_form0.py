"""FORM 0 vs FORM 7 on the paper case, alternated in one process (same load), medians of 3 rounds."""
import json, statistics, sys
import numba
from sphrun.study import bench
threads = int(sys.argv[1]) if len(sys.argv) > 1 else 1
numba.set_num_threads(threads)
cases = {"taylor_bar_4k": [], "taylor_bar_4k_form7": ["CONTROL_SPH.FORM=7"], "taylor_bar_4k_form8": ["CONTROL_SPH.FORM=8"]}
for name, sets in cases.items():
    bench.run_case(name, sets, 20)  # compile / warm
res = {k: [] for k in cases}
for rnd in range(3):
    for name, sets in cases.items():
        res[name].append(bench.run_case(name, sets, 200))
out = []
for name, rs in res.items():
    r = dict(rs[-1])
    r["particle_steps_per_s"] = statistics.median(x["particle_steps_per_s"] for x in rs)
    r["pair_interactions_per_s"] = statistics.median(x["pair_interactions_per_s"] for x in rs)
    r["rounds"] = [x["particle_steps_per_s"] for x in rs]
    r.update(bench.machine())
    out.append(r)
print(json.dumps(out, indent=1))
