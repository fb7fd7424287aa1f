//! The exports as SciPy and NumPy read them: `scipy.io.loadmat` for `.mat`, `numpy.load`
//! (no pickle) for `.npz`. Skipped, with a note, when `python3` with SciPy and NumPy is
//! not on the path.

use asero_io::export;
use asero_rfa::{ConstraintSet, Method, RationalApproximation};
use asero_statespace::{BlockEntry, FlightCondition, Loop, ModeStates, SystemFile};
use std::path::Path;
use std::process::Command;

fn system() -> SystemFile {
    SystemFile {
        name: "toy wing".into(),
        Z: vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0], vec![0.0, 0.0, 2.5]],
        A: vec![vec![0.0, 1.0, -0.0], vec![-4.0, -0.1, 1.5e-300], vec![0.3, 7.0, -1.0 / 3.0]],
        B: vec![vec![0.0], vec![2.0], vec![-1e20]],
        Bw: vec![vec![], vec![], vec![]],
        C: vec![],
        D: vec![],
        Dw: vec![],
        partition: vec![
            BlockEntry { name: "xi".into(), start: 0, len: 1 },
            BlockEntry { name: "xi_dot".into(), start: 1, len: 1 },
            BlockEntry { name: "x_a".into(), start: 2, len: 1 },
        ],
        modes: vec![ModeStates { name: "bending".into(), model_index: 0, displacement: 0, velocity: 1 }],
        eliminated: vec![],
        inputs: vec!["aileron".into()],
        gust_inputs: vec![],
        gust_input: Default::default(),
        outputs: vec![],
        flight: FlightCondition { q: 1200.0, velocity: 50.0, density: 0.96 },
        loop_: Loop::Open,
    }
}

fn fit() -> RationalApproximation {
    RationalApproximation {
        method: Method::Roger,
        n_modes: 1,
        n_controls: 1,
        n_gusts: 1,
        A0: vec![vec![-0.1, 0.2, 0.3]],
        A1: vec![vec![-0.01, 0.02, 0.03]],
        A2: vec![vec![-0.001, 0.002, 0.0]],
        D: vec![vec![1.0, -2.0]],
        E: vec![vec![0.5, 0.25, 0.125], vec![-0.5, -0.25, -0.125]],
        R: vec![-0.2, -0.9],
        k: vec![0.0, 0.1, 0.5, 1.0],
        // Special with the one mode eliminated (see export_formats.rs for the per-term rule).
        constraints: ConstraintSet::Special { eliminated: vec![0] },
        mach: None,
    }
}

fn python_available() -> bool {
    let ok = Command::new("python3").args(["-c", "import scipy.io, numpy"]).output().is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("note: python3 with scipy and numpy not found; skipping the SciPy/NumPy read-back test");
    }
    ok
}

/// Writes `bytes` to a fresh temporary file (a unique name ending `.ext`, removed when the
/// returned value is dropped, whether the test passes or not).
fn temp_file(stem: &str, ext: &str, bytes: &[u8]) -> tempfile::NamedTempFile {
    let file = tempfile::Builder::new()
        .prefix(&format!("asero-export-{stem}-"))
        .suffix(&format!(".{ext}"))
        .tempfile()
        .unwrap();
    std::fs::write(file.path(), bytes).unwrap();
    file
}

/// Runs `script` (with `MAT` and `NPZ` bound to the paths) and asserts it succeeds.
fn run_python(mat: &Path, npz: &Path, script: &str) {
    let prelude = format!(
        "import scipy.io, numpy as np\nMAT = {:?}\nNPZ = {:?}\n\
         def eq(a, b, shape):\n    b = np.array(b, dtype=float).reshape(shape)\n    \
         assert a.shape == shape, (a.shape, shape)\n    \
         assert a.dtype == np.float64, a.dtype\n    \
         assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), (a, b)\n",
        mat.display().to_string(),
        npz.display().to_string()
    );
    let out = Command::new("python3").args(["-c", &format!("{prelude}{script}\nprint('ok')")]).output().unwrap();
    assert!(
        out.status.success(),
        "python failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "ok");
}

#[test]
fn scipy_and_numpy_read_the_system() {
    if !python_available() {
        return;
    }
    let s = system();
    let mat = temp_file("system", "mat", &export::system_to_mat(&s).unwrap());
    let npz = temp_file("system", "npz", &export::system_to_npz(&s).unwrap());
    let script = format!(
        "m = scipy.io.loadmat(MAT)\n\
         z = np.load(NPZ, allow_pickle=False)\n\
         for get in (lambda n: m[n], lambda n: z[n]):\n    \
             eq(get('Z'), {Z:?}, (3, 3))\n    \
             eq(get('A'), {A:?}, (3, 3))\n    \
             eq(get('B'), {B:?}, (3, 1))\n    \
             eq(get('Bw'), [], (3, 0))\n    \
             eq(get('C'), [], (0, 3))\n    \
             eq(get('D'), [], (0, 1))\n    \
             eq(get('Dw'), [], (0, 0))\n    \
             eq(get('partition_start_len'), [[0, 1], [1, 1], [2, 1]], (3, 2))\n    \
             eq(get('mode_states'), [[0, 0, 1]], (1, 3))\n\
         eq(m['q'], 1200.0, (1, 1)); eq(m['velocity'], 50.0, (1, 1)); eq(m['density'], 0.96, (1, 1))\n\
         eq(z['q'], 1200.0, ()); eq(z['velocity'], 50.0, ()); eq(z['density'], 0.96, ())\n\
         assert [str(x).rstrip() for x in m['partition_names']] == ['xi', 'xi_dot', 'x_a'], m['partition_names']\n\
         assert list(z['partition_names']) == ['xi', 'xi_dot', 'x_a'], z['partition_names']\n\
         assert str(m['name'][0]) == 'toy wing', m['name']\n\
         assert str(z['name']) == 'toy wing', z['name']\n\
         assert [str(x).rstrip() for x in m['inputs']] == ['aileron'], m['inputs']\n\
         assert m['outputs'].size == 0 and z['outputs'].shape == (0,)\n\
         assert [str(x) for x in m['mode_names']] == ['bending'] and list(z['mode_names']) == ['bending']\n",
        Z = s.Z,
        A = s.A,
        B = s.B,
    );
    run_python(mat.path(), npz.path(), &script);
}

#[test]
fn scipy_and_numpy_read_the_fit() {
    if !python_available() {
        return;
    }
    let f = fit();
    let mat = temp_file("fit", "mat", &export::fit_to_mat(&f).unwrap());
    let npz = temp_file("fit", "npz", &export::fit_to_npz(&f).unwrap());
    let script = format!(
        "m = scipy.io.loadmat(MAT)\n\
         z = np.load(NPZ, allow_pickle=False)\n\
         for get in (lambda n: m[n], lambda n: z[n]):\n    \
             eq(get('A0'), {A0:?}, (1, 3))\n    \
             eq(get('A1'), {A1:?}, (1, 3))\n    \
             eq(get('A2'), {A2:?}, (1, 3))\n    \
             eq(get('D'), {D:?}, (1, 2))\n    \
             eq(get('E'), {E:?}, (2, 3))\n\
         eq(m['R'], {R:?}, (2, 1)); eq(z['R'], {R:?}, (2,))\n\
         eq(m['k'], {k:?}, (4, 1)); eq(z['k'], {k:?}, (4,))\n\
         eq(m['n_modes'], 1, (1, 1)); eq(z['n_gusts'], 1, ())\n\
         assert str(m['method'][0]) == 'roger' and str(z['method']) == 'roger'\n\
         import json\n\
         for get in (lambda n: m[n], lambda n: z[n]):\n    \
             eq(get('A1_match_k'), [[0.0, 1.0, 0.0]], (1, 3))\n    \
             eq(get('A2_match_k'), [[0.0, 1.0, 0.0]], (1, 3))\n\
         assert json.loads(str(m['constraints'][0])) == {{'special': {{'eliminated': [0]}}}}, m['constraints']\n\
         assert json.loads(str(z['constraints'])) == {{'special': {{'eliminated': [0]}}}}, z['constraints']\n",
        A0 = f.A0,
        A1 = f.A1,
        A2 = f.A2,
        D = f.D,
        E = f.E,
        R = f.R,
        k = f.k,
    );
    run_python(mat.path(), npz.path(), &script);
}
