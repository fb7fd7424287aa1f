//! The Python binding's tests in `cargo xtask ci`: a virtual environment under
//! `target/py-venv` (`python3 -m venv`), maturin, pytest, NumPy and python-control from
//! PyPI, the module built into it by `maturin develop` with the cargo target directory and
//! the CI environment of the other cargo commands (so the dependencies the tests compiled
//! are reused), then pytest on `crates/asero-py/tests` against the `asero` binary the
//! tests built.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The packages the tests need, from PyPI.
pub const PACKAGES: [&str; 4] = ["maturin>=1.9,<2", "pytest", "numpy", "control"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace root").to_path_buf()
}

/// The `python3` to make the environment with (`$PYTHON` overrides it): it must run and be
/// at least 3.9, else an error that says what to install.
pub fn find() -> Result<String> {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let out = Command::new(&python)
        .args(["-c", "import sys, venv; print(sys.version_info >= (3, 9))"])
        .output()
        .map_err(|e| anyhow::anyhow!("cannot run `{python}` ({e})"))
        .and_then(|o| if o.status.success() { Ok(o) } else { bail!("`{python}` has no venv module") });
    match out {
        Ok(o) if String::from_utf8_lossy(&o.stdout).trim() == "True" => Ok(python),
        Ok(_) => bail!("cargo xtask ci: `{python}` is older than Python 3.9, which the asero module needs"),
        Err(e) => bail!(
            "cargo xtask ci needs Python 3.9 or newer with its venv module for the Python binding's tests \
             (crates/asero-py): {e}. Install it (Debian: apt-get install python3 python3-venv) or set PYTHON \
             to an interpreter"
        ),
    }
}

/// Makes the environment, builds the module into it and runs pytest.
pub fn test(python: &str) -> Result<()> {
    let root = root();
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let venv = target.join("py-venv");
    let bin = venv.join("bin");
    if !bin.join("python").exists() {
        let mut make = Command::new(python);
        make.arg("-m").arg("venv").arg(&venv);
        crate::run(make).context("making the virtual environment for the Python tests")?;
    }
    let mut pip = Command::new(bin.join("python"));
    pip.args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check"]).args(PACKAGES);
    crate::run(pip).context("installing maturin, pytest, numpy and control from PyPI into target/py-venv")?;
    let mut build = Command::new(bin.join("maturin"));
    build
        .current_dir(root.join("crates/asero-py"))
        .args(["develop", "--locked", "--quiet"])
        .env("VIRTUAL_ENV", &venv)
        .env("CARGO_TARGET_DIR", &target)
        .envs(crate::CI_ENV);
    crate::run(build).context("building the Python module (maturin develop)")?;
    let mut pytest = Command::new(bin.join("python"));
    pytest
        .current_dir(&root)
        .args(["-m", "pytest", "-q", "crates/asero-py/tests"])
        .env("ASERO_BIN", target.join("debug").join(exe("asero")));
    crate::run(pytest).context("the Python tests (pytest crates/asero-py/tests)")
}

fn exe(name: &str) -> String {
    format!("{name}{}", std::env::consts::EXE_SUFFIX)
}
