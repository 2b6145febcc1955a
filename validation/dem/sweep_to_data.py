#!/usr/bin/env python3
"""A `terra dem sweep` result (sweep.csv) as measured data for `terra diagnose` (MODEL.md §8).

usage: sweep_to_data.py SWEEP_CSV DATA_CSV "COMMAND THAT MADE IT" [LOAD_N]
sigma of each cell = the sweep's _sd column (one seed: the spread of the steady-phase samples;
several seeds: the spread over the seeds).
"""
import csv
import sys

src, dst, command = sys.argv[1], sys.argv[2], sys.argv[3]
load = sys.argv[4] if len(sys.argv) > 4 else "1000"
rows = list(csv.DictReader(open(src)))
with open(dst, "w") as f:
    f.write("# %s; sigma = the sweep's sd\n" % command)
    f.write("slip,load_N,drawbar_pull_N,torque_Nm,sinkage_m,sigma_drawbar_pull_N,sigma_torque_Nm,sigma_sinkage_m\n")
    for r in rows:
        f.write(",".join([r["slip"], load, r["drawbar_pull_N"], r["torque_Nm"], r["sinkage_m"],
                          r["drawbar_pull_N_sd"], r["torque_Nm_sd"], r["sinkage_m_sd"]]) + "\n")
