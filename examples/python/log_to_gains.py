#!/usr/bin/env python3
"""From a robot log to tuned controller gains, with figures: the t3tune module end to end.

  1. identify a T3 model of F(z) + d from the committed log datasets/case_study_var0.1.csv (inputs z1, z2, z3,
     t; the settings of docs/identification.md) and compare it with the log's truth F_true;
  2. record a closed-loop log of the default controller on the case study (process noise, and measurement
     noise added to the logged states) and identify from it the quantity the controller's estimator needs,
     Delta = F(z) - F(zd) + d, on the signals it measures (e1, e3): an offline model of F(z) + d cannot serve,
     since z3 leaves the committed log's range within seconds (z3d grows like 0.32 e^t);
  3. tune the controller's gains with that model seeding the estimator, over a small scenario ensemble;
  4. simulate the case study with the default and the tuned gains and draw
       estimate_vs_truth.png  both models against their truths,
       path_z1_z3.png         the z1-z3 path of both runs against the reference,
       errors.png             e1, e2, e3 over time for both runs.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/log_to_gains.py --out runs/py-example
  (ctest runs it with --max-evaluations 6 --t-final 2; the defaults take a few minutes on 2 cores.)
"""
import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np
import t3tune

ROOT = pathlib.Path(__file__).resolve().parents[2]


def read_log(path):
    names = open(path).readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64)
    return {n: data[:, i].copy() for i, n in enumerate(names)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", default=str(ROOT / "datasets" / "case_study_var0.1.csv"))
    ap.add_argument("--out", default="runs/py-example")
    ap.add_argument("--max-evaluations", type=int, default=120, help="tuning budget")
    ap.add_argument("--t-final", type=float, default=10.0, help="horizon of the tuning scenarios and the runs, s")
    ap.add_argument("--max-iterations", type=int, default=30, help="identification iterations")
    ap.add_argument("--threads", type=int, default=0, help="0: every core")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    # 1. The committed log: a model of F(z) + d.
    log = read_log(args.log)
    threads = max(args.threads, 1)
    common = dict(interaction=1e-2, shape_prior=1e-2, upper_width=1.0, lower_width=0.6,
                  max_iterations=args.max_iterations, threads=threads)
    plant_model, report = t3tune.identify(log, type="t3", inputs=["z1", "z2", "z3", "t"], mfs=[2, 5, 2, 8],
                                          out=out / "plant_model.json", **common)
    print(f"plant model {plant_model}: validation RMSE vs F_true {report['rmse']['validation_truth']:.4f}")

    # 2. A closed-loop log (every 10th control period, states measured with noise of std 0.01) and a model of
    #    Delta on (e1, e3).
    run = t3tune.simulate({"scenario": {"t_final": 10.0, "process_noise": {"variance": 0.05, "seed": 11}}})
    rows = slice(None, None, 10)
    rng = np.random.default_rng(5)
    robot_log = {k: v[rows].copy() for k, v in run["trajectory"].items()}
    for k in ["z1", "z2", "z3", "e1", "e2", "e3"]:
        robot_log[k] += 0.01 * rng.standard_normal(robot_log[k].shape)
    error_model, report = t3tune.identify(robot_log, type="t3", frame="error", inputs=["e1", "e3"], mfs=[5, 5],
                                          out=out / "estimator_model.json", **common)
    print(f"estimator model {error_model}: validation RMSE vs Delta {report['rmse']['validation_truth']:.4f}")

    # 3. Tuning with that model seeding every scenario's estimator.
    config = {"scenario": {"t_final": args.t_final},
              "controller": {"estimator_model": str((out / "estimator_model.json").resolve())}}
    (out / "config.yaml").write_text(json.dumps(config, indent=2))  # JSON is YAML; `t3tune tune --config` reads it
    spec = {
        "description": "log_to_gains example",
        "variables": ["l11", "l22", "l33", "q0", "eta", "mu"],
        "objective": {"w_rmse": 1.0, "w_energy": 0.05, "penalties": {"total_variation": 0.002}},
        "scenarios": {"vary": {"initial_error": [[1, 0, 1], [-1, 0, -1]],
                               "process_noise": [{"variance": 0.0}, {"variance": 0.05, "seed": 11}]}},
        "algorithm": "BOBYQA", "seed": 1, "budget": {"max_evaluations": args.max_evaluations},
    }

    def progress(info):
        if info["evaluations"] % 10 == 0 or info["evaluations"] == info["budget"]:
            print(f"  tune: {info['evaluations']}/{info['budget']}  best {info['best_cost']:.4f}", flush=True)

    tuned = t3tune.tune(spec, config=out / "config.yaml", out_dir=out / "tune", threads=args.threads,
                        progress=progress)
    print(f"tuned ({tuned['termination']}): cost {tuned['initial_cost']:.4f} -> {tuned['best_cost']:.4f}")
    print("gains:", ", ".join(f"{k} = {v:.5g}" for k, v in tuned["gains"].items()))

    # 4. The case study with the default and the tuned gains.
    default_run = t3tune.simulate(config)
    tuned_run = t3tune.simulate(config, params={"gains": tuned["gains"]})
    for name, r in [("default", default_run), ("tuned", tuned_run)]:
        s = r["summary"]
        print(f"{name}: tracking RMSE {s['tracking_rmse']:.4f}, energy {s['energy']:.4g}, status {s['status']}")

    fig, axes = plt.subplots(2, 1, figsize=(8, 6))
    axes[0].plot(log["t"], log["F_true"], "k", lw=1.5, label="truth F + d")
    axes[0].plot(log["t"], plant_model.evaluate(np.column_stack([log[k] for k in plant_model.input_names])), "C1",
                 lw=1, label="T3 model (committed log)")
    axes[0].set(xlabel="t [s]", ylabel="F(z) + d")
    rt = robot_log["t"]
    axes[1].plot(rt, robot_log["F_true"], "k", lw=1.5, label="truth Delta")
    axes[1].plot(rt, error_model.evaluate(np.column_stack([robot_log["e1"], robot_log["e3"]])), "C2", lw=1,
                 label="T3 model (closed-loop log)")
    axes[1].set(xlabel="t [s]", ylabel="F(z) - F(zd) + d")
    for ax in axes:
        ax.legend()
    fig.suptitle("Identified models against the truth")
    fig.tight_layout()
    fig.savefig(out / "estimate_vs_truth.png", dpi=120)

    fig, ax = plt.subplots(figsize=(5, 5))
    tr = default_run["trajectory"]
    ax.plot(tr["zd1"], tr["zd3"], "k--", lw=1, label="reference")
    for name, r in [("default", default_run), ("tuned", tuned_run)]:
        ax.plot(r["trajectory"]["z1"], r["trajectory"]["z3"], lw=1.2, label=name)
    ax.set(xlabel="z1", ylabel="z3", title="z1-z3 path (chained-form coordinates)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "path_z1_z3.png", dpi=120)

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 6))
    for i, ax in enumerate(axes):
        for name, r in [("default", default_run), ("tuned", tuned_run)]:
            ax.plot(r["trajectory"]["t"], r["trajectory"][f"e{i + 1}"], lw=1, label=name)
        ax.set_ylabel(f"e{i + 1}")
    axes[0].legend()
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Tracking errors")
    fig.tight_layout()
    fig.savefig(out / "errors.png", dpi=120)
    print("wrote", ", ".join(str(out / f) for f in ["estimate_vs_truth.png", "path_z1_z3.png", "errors.png"]))


if __name__ == "__main__":
    main()
