"""The Python side of the binding-overhead figure of docs/python.md (not a test: a
script, `python crates/asero-py/tests/overhead.py`): the time of
`fit.state_space(density=1.225, velocity=200.0)` on the default model, and of the same
call with all seven matrices fetched as NumPy arrays, best of 7 x 200 calls. Compare with
`cargo run -p asero-py --example state_space_timing` in the same profile."""

import timeit

import asero

fit = asero.samples("fighter-wing").fit()


def call():
    return fit.state_space(density=1.225, velocity=200.0)


def call_and_arrays():
    ss = call()
    return ss.Z, ss.A, ss.B, ss.Bw, ss.C, ss.D, ss.Dw


for name, fn in [("state_space", call), ("state_space + 7 arrays", call_and_arrays)]:
    best = min(timeit.repeat(fn, number=200, repeat=7)) / 200
    print(f"python {name}, fighter wing ({call().shape[0]} states): {best * 1e6:.1f} us per call")
