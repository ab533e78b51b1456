#!/usr/bin/env python3
"""Python-side cost of t3tune.Model.evaluate against a vectorised numpy implementation of the same FLS and the
library's C++ evaluator called in a C++ loop (Model._time_cpp_batch: no Python inside the timed loop).

  PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate_bench.py            # check + timings
  PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate_bench.py --check-only   # ctest

The numpy reference follows the definition (docs/evaluator.md): each input clamped to its centres' range;
U_a = 1 - min(1, |x - c| / wu)^(1/a), L_a = 1 - min(1, |x - c| / wl)^a at every distinct slice level a;
F_a = sum_l (Ubar_l wbar_l + Llow_l wlow_l) / sum_l (Ubar_l + Llow_l) with product firing over the full grid
(the numerator as one einsum over the grid, the denominator factorised over the inputs);
y = sum_k (au_k F_au_k + al_k F_al_k) / sum_k (au_k + al_k). It is checked against the module to 1e-12 on
T1 / T2 / T3 models of 1 to 3 inputs, points inside and outside the centres' range.

Timings: the best of several repeats of each (the module and the C++ batch interleaved), all in this process.
Models: T3 with the default slices (6 distinct levels), centres evenly spaced on [-2, 2], wu = 1.5 and wl = 1.0
times the spacing, consequents uniform in [-1, 1] (numpy seed 42); points uniform in [-2, 2]^n (seed 7).
"""
import argparse
import string
import sys
import time

import numpy as np
import t3tune


def numpy_evaluate(model, x, chunk=8192):
    """y at the rows of x (n, k) by the definition, vectorised over points (chunks bound the memory)."""
    d = model.to_dict()
    inputs = d["inputs"]
    slices = np.array(d["slices"], dtype=np.float64)  # (K, 2): al, au
    levels = np.unique(slices)
    mfs = [len(i["centres"]) for i in inputs]
    wbar = np.array(d["rules"]["upper"], dtype=np.float64).reshape(mfs)
    wlow = np.array(d["rules"]["lower"], dtype=np.float64).reshape(mfs)
    letters = string.ascii_lowercase[: len(inputs)]
    # 'zaq,zbq,abc->zq': points z, levels q, one letter per input's MF index (the last input fastest, as the
    # rules enumerate the grid).
    spec = ",".join(f"z{l}q" for l in letters) + f",{letters}->zq"
    al_index = np.searchsorted(levels, slices[:, 0])
    au_index = np.searchsorted(levels, slices[:, 1])
    total = slices.sum()
    y = np.empty(len(x))
    for start in range(0, len(x), chunk):
        xs = x[start:start + chunk]
        upper, lower = [], []
        for i, inp in enumerate(inputs):
            c = np.array(inp["centres"])
            wu = np.array(inp["upper_widths"])
            wl = np.array(inp["lower_widths"])
            dist = np.abs(np.clip(xs[:, i], c.min(), c.max())[:, None] - c[None, :])
            du = np.minimum(1.0, dist / wu)[:, :, None]
            dl = np.minimum(1.0, dist / wl)[:, :, None]
            upper.append(1.0 - du ** (1.0 / levels))  # (n, N_i, Q)
            lower.append(1.0 - dl ** levels)
        num = np.einsum(spec, *upper, wbar, optimize=True) + np.einsum(spec, *lower, wlow, optimize=True)
        den = np.prod([u.sum(axis=1) for u in upper], axis=0) + np.prod([l.sum(axis=1) for l in lower], axis=0)
        f = np.divide(num, den, out=np.zeros_like(num), where=den != 0)
        y[start:start + chunk] = (f[:, au_index] @ slices[:, 1] + f[:, al_index] @ slices[:, 0]) / total
    return y


def random_model(type_, mfs, seed=42):
    m = t3tune.Model.grid(type_, [f"x{i + 1}" for i in range(len(mfs))], [(-2.0, 2.0)] * len(mfs), mfs)
    d = m.to_dict()
    rng = np.random.default_rng(seed)
    n = int(np.prod(mfs))
    d["rules"]["upper"] = rng.uniform(-1.0, 1.0, n).tolist()
    d["rules"]["lower"] = d["rules"]["upper"] if type_ == "t1" else rng.uniform(-1.0, 1.0, n).tolist()
    return t3tune.Model.from_dict(d)


def check():
    worst = 0.0
    for type_ in ["t1", "t2", "t3"]:
        for mfs in [[4], [5, 5], [3, 4, 5]]:
            model = random_model(type_, mfs)
            x = np.random.default_rng(3).uniform(-2.5, 2.5, (5000, len(mfs)))  # beyond the range too (clamped)
            diff = np.max(np.abs(numpy_evaluate(model, x) - model.evaluate(x)))
            worst = max(worst, diff)
            print(f"check {type_} {'x'.join(map(str, mfs))}: max |numpy - module| = {diff:.2e}")
    ok = worst <= 1e-12
    print(f"numpy reference {'agrees' if ok else 'DISAGREES'} with the module to 1e-12 (worst {worst:.2e})")
    return ok


def best_of(fn, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench(num_points, repeats):
    print(f"\n{'model':<12} {'what':<28} {'ns/point':>12}")
    for mfs in [[5, 5], [5, 5, 5]]:
        model = random_model("t3", mfs)
        name = "t3 " + "x".join(map(str, mfs))
        x = np.random.default_rng(7).uniform(-2.0, 2.0, (num_points, len(mfs)))
        point = x[0].copy()
        calls = 20000
        one_module = best_of(lambda: [model.evaluate(point) for _ in range(calls)], repeats) / calls
        one_cpp = model._time_cpp_batch(x[:1], calls) / calls
        one_numpy = best_of(lambda: [numpy_evaluate(model, x[:1]) for _ in range(200)], repeats) / 200
        # Interleaved, so that a change in the machine's load affects both alike.
        many_module = many_cpp = float("inf")
        for _ in range(repeats):
            many_module = min(many_module, best_of(lambda: model.evaluate(x), 1) / num_points)
            many_cpp = min(many_cpp, model._time_cpp_batch(x, 1) / num_points)
        many_numpy = best_of(lambda: numpy_evaluate(model, x), max(1, repeats // 2)) / num_points
        rows = [("1 point: module", one_module), ("1 point: C++ call", one_cpp), ("1 point: numpy", one_numpy),
                (f"{num_points} points: module", many_module), (f"{num_points} points: C++ batch", many_cpp),
                (f"{num_points} points: numpy", many_numpy)]
        for what, seconds in rows:
            print(f"{name:<12} {what:<28} {seconds * 1e9:12.1f}")
        print(f"{name:<12} module / C++ batch = {many_module / many_cpp:.3f} (target <= 1.2); "
              f"numpy / module = {many_numpy / many_module:.1f} (target >= 20)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check-only", action="store_true")
    ap.add_argument("--points", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    ok = check()
    if not args.check_only:
        bench(args.points, args.repeats)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
