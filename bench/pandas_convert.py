#!/usr/bin/env python3
"""The pandas/numpy way to do what `railval calibrate` + `railval convert` do.

    python3 bench/pandas_convert.py STEPS.csv RECORD.csv FORCES.csv

read_csv the load steps, fit per wheel eps = S F + eps0 by numpy lstsq on
[P Q 1], read_csv the whole record, solve F = S^-1 (eps - eps0) for every
wheel, to_csv the forces (pass-through channels kept, strain dropped). pandas
defaults throughout, as an engineer would write it: read_csv's default float
parser (fast, not correctly rounded, unlike railval's), to_csv's repr floats.
Prints its own wall time.
Used by bench/convert_throughput (docs/performance.md) as the baseline an
engineer would otherwise write; not a railval component.
"""
import sys
import time

import numpy as np
import pandas as pd


def main(steps_csv, record_csv, out_csv):
    t0 = time.perf_counter()
    steps = pd.read_csv(steps_csv, comment="#")
    fits = {}
    for (ws, wheel), g in steps.groupby(["wheelset", "wheel"]):
        x = np.column_stack([g["P_kN"], g["Q_kN"], np.ones(len(g))])
        coef, *_ = np.linalg.lstsq(x, g[["eps_P", "eps_Q"]].to_numpy(), rcond=None)
        s = coef[:2].T  # rows: eps_P, eps_Q; columns: P, Q  -> [Kp Epq; Eqp Kq]
        fits[f"{ws}.{wheel}"] = (np.linalg.inv(s), coef[2])
    rec = pd.read_csv(record_csv, comment="#")
    strain = [c for c in rec.columns if ".eps_" in c]
    out = rec.drop(columns=strain)
    for wid, (inv, eps0) in sorted(fits.items()):
        eps = rec[[f"{wid}.eps_P", f"{wid}.eps_Q"]].to_numpy() - eps0
        f = eps @ inv.T
        out[f"{wid}.P_kN"] = f[:, 0]
        out[f"{wid}.Q_kN"] = f[:, 1]
    out.to_csv(out_csv, index=False, float_format=None)
    print(f"pandas_convert: {len(rec)} rows in {time.perf_counter() - t0:.2f} s")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
