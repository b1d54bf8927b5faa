"""Microseconds per xi(x) evaluation for the paper's 625-rule basis.

Run: .venv/bin/python benchmarks/bench_fuzzy_basis.py
Also times the brute-force loop over rules in the same run and prints the ratio.
"""

import itertools
import timeit

import numpy as np

from afofc_drake.laws.fuzzy import paper_basis


def brute_force(basis, x):
    p = np.array([np.prod([basis.sets[i][a](x[i]) for i, a in enumerate(c)])
                  for c in itertools.product(*[range(k) for k in basis.shape])])
    return p / p.sum()


def best_us(fn, number, repeat=5):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def main():
    basis = paper_basis()
    xs = np.random.default_rng(0).uniform(-1.5, 1.5, (64, 4))
    state = {"i": 0}

    def one():
        state["i"] = (state["i"] + 1) % 64
        return basis(xs[state["i"]])

    fast = best_us(one, 20000)
    slow = best_us(lambda: brute_force(basis, xs[0]), 20, repeat=3)
    print(f"xi, {basis.num_rules} rules, vectorised: {fast:8.1f} us per evaluation")
    print(f"xi, {basis.num_rules} rules, brute force: {slow:8.1f} us per evaluation")
    print(f"speed-up (same run): {slow / fast:.0f}x")


if __name__ == "__main__":
    main()
