"""RA605 accuracy and speed: batched IK and inverse dynamics vs Pinocchio's rnea per configuration.

    python benchmarks/arm_speed.py [--poses 100000] [--configs 200000] [--repeats 3] [--out benchmarks/results/arm_speed.json]

Everything is measured in the same run on the same machine (threads: IROBOTICS_ARM_THREADS, default 2;
pin to 2 cores with ``taskset -c 0,1``). Targets:
IK round trip mean <= 1e-9 mm and max <= 1e-6 mm over 100,000 random in-limit configurations away from
singularities (|sin theta5| > 0.05); fk == MuJoCo flange site to 1e-9 m; inverse dynamics == mj_inverse
to 1e-8 N m (Pinocchio second oracle); batched IK >= 1,000,000 poses/s (all 8 branches); batched
inverse dynamics >= 1,600,000 configurations/s and >= 2x Pinocchio rnea called per configuration.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import mujoco
import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

from irobotics.robots import ra605 as A
from irobotics.robots.ra605._parallel import _threads
from irobotics.robots.ra605.pinocchio_model import pinocchio_model


def best_rate(fn, n: int, repeats: int) -> float:
    fn()  # warm-up (thread pool, caches)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return n / best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=100_000)
    ap.add_argument("--configs", type=int, default=200_000)
    ap.add_argument("--pin-calls", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/arm_speed.json")
    args = ap.parse_args()
    P = A.DEFAULT
    rng = np.random.default_rng(0)
    res: dict = {"machine": platform.processor() or platform.machine(), "cpu_count": os.cpu_count(),
                 "affinity": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                 "threads": _threads()}

    # -- IK accuracy over random configurations -----------------------------------------------------
    q = rng.uniform(P.lower, P.upper, (int(args.poses * 1.1) + 10, 6))
    q = q[np.abs(np.sin(q[:, 4])) > 0.05][: args.poses]
    T = A.fk(q)
    qb, valid = A.ik(T)
    Tb = A.fk(qb, check_limits=False)
    err = np.linalg.norm(Tb[..., :3, 3] - T[:, None, :3, 3], axis=-1)[valid] * 1e3
    rot = np.abs(Tb[..., :3, :3] - T[:, None, :3, :3]).max(axis=(-1, -2))[valid]
    d = np.abs(np.angle(np.exp(1j * (qb - q[:, None, :])))).max(-1)
    res["ik_accuracy"] = {"configs": int(len(q)), "valid_branches": int(valid.sum()), "mean_mm": float(err.mean()),
                          "max_mm": float(err.max()), "max_rotation_error": float(rot.max()),
                          "original_found_share": float(((d < 1e-6) & valid).any(1).mean())}

    # -- fk and inverse dynamics against MuJoCo and Pinocchio ----------------------------------------
    model = A.mujoco_model(P)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT) | int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
    data = mujoco.MjData(model)
    n_o = 1000
    qo, qdo, qddo = q[:n_o], rng.normal(0, 1.5, (n_o, 6)), rng.normal(0, 3, (n_o, 6))
    tau = A.inverse_dynamics(qo, qdo, qddo)
    sid = model.site("flange").id
    fk_err = id_err = 0.0
    for i in range(n_o):
        data.qpos[:6], data.qvel[:6], data.qacc[:6] = qo[i], qdo[i], qddo[i]
        mujoco.mj_inverse(model, data)
        id_err = max(id_err, float(np.abs(data.qfrc_inverse[:6] - tau[i]).max()))
        fk_err = max(fk_err, float(np.abs(data.site_xpos[sid] - T[i, :3, 3]).max()),
                     float(np.abs(data.site_xmat[sid].reshape(3, 3) - T[i, :3, :3]).max()))
    res["fk_vs_mujoco_max_m"] = fk_err
    res["id_vs_mj_inverse_max_Nm"] = id_err
    import pinocchio as pin

    pm = pinocchio_model(P)
    pdata = pm.createData()
    res["id_vs_pinocchio_max_Nm"] = float(max(np.abs(pin.rnea(pm, pdata, qo[i], qdo[i], qddo[i]) - tau[i]).max() for i in range(n_o)))

    # -- speed --------------------------------------------------------------------------------------
    res["ik_poses_per_s"] = best_rate(lambda: A.ik(T), len(T), args.repeats)
    qc = rng.uniform(P.lower, P.upper, (args.configs, 6))
    qdc, qddc = rng.normal(0, 1.5, qc.shape), rng.normal(0, 3, qc.shape)
    res["id_configs_per_s"] = best_rate(lambda: A.inverse_dynamics(qc, qdc, qddc, check_limits=False), len(qc), args.repeats)
    res["id_configs_per_s_checked"] = best_rate(lambda: A.inverse_dynamics(qc, qdc, qddc), len(qc), args.repeats)
    m = args.pin_calls
    qs, vs, as_ = list(qc[:m]), list(qdc[:m]), list(qddc[:m])

    def pin_loop():
        for i in range(m):
            pin.rnea(pm, pdata, qs[i], vs[i], as_[i])

    res["pinocchio_rnea_per_config_per_s"] = best_rate(pin_loop, m, args.repeats)
    res["id_speedup_vs_pinocchio"] = res["id_configs_per_s"] / res["pinocchio_rnea_per_config_per_s"]
    res["targets"] = {
        "ik_mean_le_1e-9_mm": res["ik_accuracy"]["mean_mm"] <= 1e-9,
        "ik_max_le_1e-6_mm": res["ik_accuracy"]["max_mm"] <= 1e-6,
        "fk_vs_mujoco_le_1e-9_m": fk_err <= 1e-9,
        "id_vs_mj_inverse_le_1e-8_Nm": id_err <= 1e-8,
        "id_vs_pinocchio_le_1e-8_Nm": res["id_vs_pinocchio_max_Nm"] <= 1e-8,
        "ik_ge_1e6_poses_per_s": res["ik_poses_per_s"] >= 1e6,
        "id_ge_1.6e6_configs_per_s": res["id_configs_per_s"] >= 1.6e6,
        "id_ge_2x_pinocchio": res["id_speedup_vs_pinocchio"] >= 2.0,
    }
    write_result(args.out, res)
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
