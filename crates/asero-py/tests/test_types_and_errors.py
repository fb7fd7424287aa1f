"""NumPy dtypes and shapes, the python-control round trip, and bad input from Python:
every one must raise an `asero.AseroError` (a ValueError) naming the file or field,
never crash or return NaN."""

import math

import numpy as np
import pytest

import asero


@pytest.fixture(scope="module")
def ase():
    return asero.samples("typical-section-ase").fit(lags=4)


def test_dtypes_and_shapes(ase):
    ss = ase.state_space(q=1500.0, velocity=55.0)
    n, nu, nw, ny = ss.shape
    shapes = {"Z": (n, n), "A": (n, n), "B": (n, nu), "Bw": (n, nw), "C": (ny, n), "D": (ny, nu), "Dw": (ny, nw)}
    for key, shape in shapes.items():
        a = getattr(ss, key)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape, key
        assert a.flags["C_CONTIGUOUS"]
    assert len(ss.states) == n and len(ss.inputs) == nu and len(ss.gust_inputs) == nw and len(ss.outputs) == ny
    r = ss.roots()
    assert r.dtype == np.complex128 and r.shape == (n,)
    nm, nl = len(asero.samples("typical-section-ase").modes), ase.R.shape[0]
    assert ase.A0.shape == (nm, 4) and ase.D.shape == (nm, nl) and ase.E.shape == (nl, 4)
    assert ase.R.dtype == np.float64 and ase.k.dtype == np.float64
    assert isinstance(ase.report, dict) and ase.report["status"] == ase.status


def test_python_control_round_trip(ase):
    """The eigenvalues of to_control()'s A (NumPy's solve of Z, then LAPACK's eigvals)
    equal asero's roots: an independent eigensolver on the explicit form. Tolerance 1e-9
    relative to the largest root: two backward-stable solvers on a matrix of condition
    far below 1e6."""
    control = pytest.importorskip("control")
    for q in [0.0, 1500.0, 4000.0]:
        ss = ase.state_space(q=q, velocity=55.0)
        sys = ss.to_control()
        assert isinstance(sys, control.StateSpace)
        assert list(sys.input_labels) == ss.inputs + ss.gust_inputs
        assert list(sys.output_labels) == ss.outputs and list(sys.state_labels) == ss.states
        mine = ss.roots()
        scale = np.max(np.abs(mine))
        for theirs in [np.linalg.eigvals(sys.A), sys.poles()]:
            # Each root of one list has a partner in the other, one to one.
            left = list(theirs)
            for r in mine:
                i = int(np.argmin(np.abs(np.asarray(left) - r)))
                assert abs(left[i] - r) <= 1e-9 * scale, (r, left[i])
                left.pop(i)
    # A step response runs on it (the explicit system is well formed).
    t, y = control.step_response(ase.state_space(q=1500.0, velocity=55.0).to_control(), T=np.linspace(0, 1, 50),
                                 input=0)
    assert np.all(np.isfinite(y))


def raises(kind, fn, *, file=None, field=None, match=None):
    with pytest.raises(kind, match=match) as info:
        fn()
    e = info.value
    assert isinstance(e, asero.AseroError) and isinstance(e, ValueError)
    if file is not None:
        assert e.file == str(file) and str(file) in str(e)
    if field is not None:
        assert e.field == field, (e.field, str(e))
    return e


def test_missing_and_unreadable_files(tmp_path, fixtures):
    raises(asero.FileError, lambda: asero.Model.load(tmp_path / "none.ron"), match="none.ron: cannot read")
    folder = tmp_path / "folder.ron"
    folder.mkdir()
    raises(asero.FileError, lambda: asero.Model.load(folder), match="is a directory")
    raises(asero.ModelError, lambda: asero.Model.load(tmp_path / "model.txt"), match="expected .ron or .json")
    bad = tmp_path / "utf16.ron"
    bad.write_bytes(b"\xff\xfe(\x00")
    raises(asero.FileError, lambda: asero.Model.load(bad), match="UTF-16")
    raises(asero.FileError, lambda: asero.import_op4(tmp_path / "x.op4", [0.1, 0.2], 1.0))
    raises(asero.FileError, lambda: asero.build(tmp_path / "p.ron"))


@pytest.mark.parametrize("name,field", [("mass-not-symmetric.ron", "mass"), ("nan-entry.ron", None),
                                        ("infinite-entry.ron", None), ("malformed.json", None),
                                        ("duplicate-mode.ron", None), ("negative-k.ron", None)])
def test_invalid_models_name_file_and_field(fixtures, name, field):
    path = fixtures / "invalid" / name
    e = raises(asero.ModelError, lambda: asero.Model.load(path), file=path, field=field)
    assert str(e).startswith(str(path) + ": ")


def test_bad_model_dicts(fixtures):
    d = asero.Model.load(fixtures / "two-mode-example.ron").to_dict()
    raises(asero.ModelError, lambda: asero.Model.from_dict([1, 2]), match="expected a dict")
    nan = dict(d, mass=[[math.nan, 0.0], [0.0, 1.0]])
    raises(asero.ModelError, lambda: asero.Model.from_dict(nan), match="finite")
    huge = dict(d, stiffness=[[1e308, 0.0], [0.0, 1.0]])
    raises(asero.ModelError, lambda: asero.Model.from_dict(huge), field="stiffness[0][0]", match="1e100")
    wrong = dict(d, mass=[[1.0, 0.0]])
    raises(asero.ModelError, lambda: asero.Model.from_dict(wrong))
    raises(asero.ModelError, lambda: asero.Model.from_dict(dict(d, mass="heavy")))
    raises(asero.ModelError, lambda: asero.Model.from_dict(dict(d, mass={1, 2})), match="not model data")
    raises(asero.ModelError, lambda: asero.samples("no-such"), match="unknown sample")


def test_bad_fit_settings():
    m = asero.samples("typical-section-ase")
    for lags in [0, -1, 10**6, 10**30, "four", True, 2.5]:
        raises(asero.FitError, lambda: m.fit(lags=lags), field="lags")
    raises(asero.FitError, lambda: m.fit(method="pade"), field="method")
    raises(asero.FitError, lambda: m.fit(constraints="special:wing"), field="constraints")
    raises(asero.FitError, lambda: m.fit(constraints=[7]), field="constraints")
    raises(asero.FitError, lambda: m.fit(optimize_roots="newton"), field="optimize_roots")
    with pytest.raises(TypeError):
        m.fit(method=4)


def test_bad_flight_conditions_and_gains(ase):
    for q, v in [(math.nan, 50.0), (1000.0, math.inf), (-1.0, 50.0), (1e308, 50.0), (1000.0, 0.0)]:
        raises(asero.StateSpaceError, lambda: ase.state_space(q=q, velocity=v))
    raises(asero.StateSpaceError, lambda: ase.state_space(velocity=50.0))
    raises(asero.StateSpaceError, lambda: ase.state_space(q=1.0, density=1.0, velocity=50.0))
    raises(asero.StateSpaceError, lambda: ase.state_space(q=1.0, velocity=5.0, gust_input="gale"), field="gust_input")
    raises(asero.StateSpaceError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[[1.0, 2.0, 3.0]]),
           field="gains")
    # A flat list of n_u n_y entries, row by row, is the matrix (as `asero ss --gains` and
    # `asero.study` take it); another count, or a 3-D array, is not.
    flat = ase.state_space(q=1.0, velocity=5.0, gains=[0.5, -0.25])
    np.testing.assert_array_equal(flat.A, ase.state_space(q=1.0, velocity=5.0, gains=[[0.5, -0.25]]).A)
    raises(asero.StateSpaceError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[1.0, 2.0, 3.0]),
           field="gains", match=r"or a flat list of 2 entries")
    raises(asero.AseroError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[[[1.0, 2.0]]]), field="gains",
           match=r"expected a 1-D or 2-D array")
    # The CLI's range of a gain, ±1e6, here too (it had none: 1e300 reached the model).
    raises(asero.StateSpaceError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[1e300, 0.0]), field="gains",
           match=r"entry 0 \(row-major\): gain = 1e300 is outside")
    raises(asero.AseroError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[[math.nan, 0.0]]), field="gains")
    raises(asero.AseroError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=[["a", "b"]]), field="gains")
    raises(asero.AseroError, lambda: ase.state_space(q=1.0, velocity=5.0, gains=np.empty((0, 0))), field="gains")
    # Integer arrays are numbers too.
    ss = ase.state_space(q=1.0, velocity=5.0, gains=np.array([[1, 0]]))
    assert np.all(np.isfinite(ss.A))


def test_bad_reductions(ase):
    ss = ase.state_space(q=1000.0, velocity=50.0)
    raises(asero.ReduceError, lambda: ss.reduce("guess", 1), field="method")
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", 0), field="eliminate")
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", 2))
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", ["no such mode"]))
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", [5]))
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", 1.5), field="eliminate")
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", []), field="eliminate")
    raises(asero.ReduceError, lambda: ss.reduce("dynamic", 10**30), field="eliminate")


def test_bad_sweeps(ase):
    raises(asero.FlutterError, lambda: asero.flutter(ase))
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=-5.0))
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=math.nan, v_max=50.0))
    raises(asero.FlutterError, lambda: asero.flutter(ase, velocity=50.0, q_max=1e308))
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, method="p-k"), field="method")
    # q_min belongs to a q sweep: beside a speed sweep it was silently ignored.
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, q_min=5.0), field="q_min")
    raises(asero.FlutterError, lambda: asero.flutter("model.ron", density=1.2, v_max=50.0), field="model_or_fit")
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, method="pk", gains=[[0, 0]]),
           field="gains")
    for w in [math.nan, 0.0, -1.0, 1e9]:
        raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, omega_max=w), field="omega_max")
    # A reversed range names the keywords that set its ends, as the CLI names its flags.
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=10.0, v_min=20.0), field="v_min",
           match=r"v_min=20 is not below v_max=10")
    raises(asero.FlutterError, lambda: asero.flutter(ase, velocity=50.0, q_max=0.0), field="q_max",
           match=r"q_min \(default 0\) is not below q_max=0")
    # The CLI's ranges of its flags (limits.rs), each error naming its keyword: 1e308 had
    # reached the solver (an overflow), gains of 1e7 to 1e20 a flutter point at q = 0.
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.0, v_max=1e308), field="v_max",
           match=r"velocity = 1e308 is outside \[1e-6, 1e8\]")
    raises(asero.FlutterError, lambda: asero.flutter(ase, velocity=50.0, q_max=1e308), field="q_max")
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=2e6, v_max=50.0), field="density")
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, gains=[[1e7, 0.0]]),
           field="gains", match=r"gain = 1e7 is outside")
    raises(asero.FlutterError, lambda: asero.flutter(ase, density=1.2, v_max=50.0, gains=[0.0]), field="gains",
           match=r"shape \[1\]")


def test_bad_study_counts(fixtures):
    # Whole-number arguments: a bool, a non-int and a negative number refused here, naming
    # the argument; a huge int is the command's "more than the limit", not an OverflowError.
    model = fixtures / "typical-section-2dof.ron"
    for name in ["lags", "eliminate_up_to", "repetitions", "jobs"]:
        for bad in [True, 2.5, "3", -1]:
            raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, **{name: bad}), field=name)
    for name, match in [("lags", "more than the limit"), ("repetitions", "outside 1..="), ("jobs", "more than the limit")]:
        e = raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, **{name: 10**30}),
                   field=name, match=match)
        assert str(e).startswith(f"{name}: {10**30} ") and "--help" not in str(e), str(e)
    raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, lags=0), field="lags",
           match="^lags: the number of lags must be at least 1$")
    raises(asero.StudyError, lambda: asero.study(model, density=-1.0, v_max=4.0), field="density")
    raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, eliminate_up_to=10**30),
           field="eliminate_up_to", match=f"^eliminate_up_to: {10**30} is more than the modes of any model")
    raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, eliminate_up_to=5),
           field="eliminate_up_to", match="the model has 2 modes")
    raises(asero.StudyError, lambda: asero.study(model, density=1.0, v_max=4.0, jobs=0), field="jobs")


def test_bad_imports(fixtures, tmp_path):
    op4 = fixtures / "op4" / "ha145b.op4"
    raises(asero.ImportOp4Error, lambda: asero.import_op4(op4, [0.1, 0.2], 65.616), file=op4)
    k = [1e-6, 0.001, 0.05, 0.1, 0.2, 0.5, 1.0]
    raises(asero.ImportOp4Error, lambda: asero.import_op4(op4, k, -1.0), file=op4, field="semichord")
    raises(asero.ImportOp4Error, lambda: asero.import_op4(op4, [], 65.616), file=op4)
    raises(asero.AseroError, lambda: asero.import_op4(op4, [k], 65.616), field="k")
    raises(asero.AseroError, lambda: asero.import_op4(op4, [math.nan] * 7, 65.616), field="k")
    raises(asero.AseroError, lambda: asero.import_op4(op4, [0.1] * 7, math.inf), field="semichord")
    junk = tmp_path / "junk.op4"
    junk.write_bytes(b"\x00" * 64)
    raises(asero.ImportOp4Error, lambda: asero.import_op4(junk, [0.1], 1.0), file=junk)
    bad = tmp_path / "p.ron"
    bad.write_text("(name: 1)")
    raises(asero.ModelError, lambda: asero.build(bad), file=bad)
