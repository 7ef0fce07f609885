"""Compare `slipmap viability` with vibly's SLIP demo, cell by cell.

Usage (vibly from https://github.com/sheim/vibly, with numpy, scipy and numba installed):

    cd path/to/vibly && python path/to/slipmap/scripts/compare_vibly.py run q.json
    slipmap viability --out results/viability
    python scripts/compare_vibly.py compare path/to/vibly/q.json results/viability/viability.json

`run` computes vibly's demo grid (demos/computeQ_slip.py: 180 states, 161 angles) with its
own p_map and kernel and saves Q_map, Q_F, Q_V, S_V, S_M and the Q-map's time; `compare`
counts the cells where slipmap's exact map differs.
"""

import json
import sys
import time

import numpy as np


def run(out):
    from models import slip
    import viability as vibly

    p = {"mass": 80.0, "stiffness": 8200.0, "resting_length": 1.0, "gravity": 9.81,
         "angle_of_attack": 1 / 5 * np.pi, "actuator_resting_length": 0}
    x0 = slip.reset_leg(np.array([0, 0.85, 5.5, 0, 0, 0, 0]), p)
    p["x0"] = x0
    p["total_energy"] = slip.compute_total_energy(x0, p)
    p_map = slip.p_map
    p_map.p, p_map.x, p_map.sa2xp, p_map.xp2s = p, x0, slip.sa2xp, slip.xp2s
    grids = {"states": (np.linspace(0.1, 1, 181)[:-1],),
             "actions": (np.linspace(-10 / 180 * np.pi, 70 / 180 * np.pi, 161),)}
    p_map(*slip.sa2xp((0.5, 0.3), p))  # compile numba's functions before timing
    start = time.time()
    result = vibly.compute_Q_map(grids, p_map, parallel=True)
    seconds = time.time() - start
    q_v, s_v = vibly.compute_QV(result.q_map, grids)
    s_m = vibly.project_Q2S(q_v, grids, proj_opt=np.mean)
    json.dump({"q_map": result.q_map.tolist(), "q_fail": result.q_fail.tolist(),
               "q_v": q_v.tolist(), "s_v": s_v.tolist(), "s_m": s_m.tolist(),
               "seconds_q_map": seconds}, open(out, "w"))


def compare(vibly_file, slipmap_file):
    v = json.load(open(vibly_file))
    m = json.load(open(slipmap_file))["methods"][0]
    failed_v, failed_o = np.array(v["q_fail"]), np.array(m["failed"])
    bins = np.array([[-1 if b is None else b for b in row] for row in m["next_bin"]])
    both = ~failed_v & ~failed_o
    print(f"method {m['name']}: {failed_v.size} pairs")
    print("failure flag differs:", int((failed_v != failed_o).sum()))
    print("next-state bin differs:", int((np.array(v["q_map"])[both] != bins[both]).sum()),
          "of", int(both.sum()))
    print("viable pairs differ:", int((np.array(v["q_v"]) != np.array(m["viable"])).sum()))
    print("viable states differ:",
          int((np.array(v["s_v"]) != np.array(m["viable_states"])).sum()))
    print("largest measure difference:",
          float(np.abs(np.array(v["s_m"]) - np.array(m["measure"])).max()))
    print(f"vibly's Q-map: {v['seconds_q_map']:.1f} s wall")


if __name__ == "__main__":
    if sys.argv[1] == "run":
        run(sys.argv[2])
    else:
        compare(sys.argv[2], sys.argv[3])
