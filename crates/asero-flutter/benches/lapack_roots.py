#!/usr/bin/env python3
"""LAPACK's time for the roots of the systems `asero ss` exports (the reference of the
root-extraction benchmark, `cargo bench -p asero-flutter --bench roots`; results in
benches/README.md).

Usage: lapack_roots.py FILE [FILE ...]

Each FILE is either `asero ss MODEL --q Q --velocity V --out SYSTEM.npz` (the state matrix
Z^-1 A is then formed once, numpy.linalg.solve) or a state matrix as `.npy`, as
`ASERO_EXPORT_NPY=DIR cargo bench -p asero-flutter --bench roots` writes every matrix that
bench times (DIR/roots-N.npy). Each state matrix is then timed, on one thread
(threadpoolctl), 15 repetitions of a timeit loop, the best and the median (criterion's
estimate for asero is a median of its samples: compare medians when the machine is not
quiet, where the best of LAPACK's repetitions and criterion's median differ most):
  - scipy.linalg.eigvals: LAPACK dgeev, eigenvalues only (balancing, Hessenberg, QR);
  - numpy.linalg.eig: dgeev with right eigenvectors.
Needs numpy and scipy (threadpoolctl optional: without it, set OPENBLAS_NUM_THREADS=1).
"""
import os
import sys
import timeit

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.linalg  # noqa: E402

try:
    from threadpoolctl import threadpool_limits
except ImportError:  # pragma: no cover
    threadpool_limits = None


def best_and_median_us(f, number):
    times = sorted(t / number * 1e6 for t in timeit.repeat(f, number=number, repeat=15))
    return times[0], times[len(times) // 2]


def main(paths):
    if not paths:
        sys.exit(__doc__)
    limit = threadpool_limits(limits=1) if threadpool_limits else None
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, one thread")
    print("file | n | sum |A| | dgeev values, best / median (us) | dgeev + right vectors, best / median (us)")
    for path in paths:
        if path.endswith(".npy"):
            s = np.load(path)
            a = s
        else:
            d = np.load(path)
            z, a = d["Z"], d["A"]
            s = np.linalg.solve(z, a)
        n = s.shape[0]
        number = max(10, int(2e6 / n**3))
        vb, vm = best_and_median_us(lambda: scipy.linalg.eigvals(s, check_finite=False), number)
        eb, em = best_and_median_us(lambda: np.linalg.eig(s), number)
        print(f"{os.path.basename(path)} | {n} | {np.abs(a).sum():.12e} | {vb:.1f} / {vm:.1f} | {eb:.1f} / {em:.1f}")
    if limit is not None:
        limit.unregister() if hasattr(limit, "unregister") else None


if __name__ == "__main__":
    main(sys.argv[1:])
