"""asero from Python: reduced-order aeroservoelastic models as NumPy arrays.

A thin layer over the asero Rust crates (docs/python.md): models (`Model.load`,
`Model.from_dict`, `samples`, `import_op4`, `build`), rational approximations
(`Model.fit` -> `Fit`), state-space systems (`Fit.state_space` -> `StateSpace`,
`.reduce`, `.roots`, `.to_control`) flutter (`flutter`) and the seed's study (`study`). Every error is an
`AseroError` (a `ValueError`) with `file` and `field` attributes; a result that may be off
is an `AseroWarning` (a `UserWarning`), as the CLI warns on stderr.
"""

from ._asero import (
    AseroError,
    AseroWarning,
    FileError,
    Fit,
    FitError,
    FlutterError,
    ImportOp4Error,
    Model,
    ModelError,
    ReduceError,
    StateSpace,
    StateSpaceError,
    StudyError,
    __version__,
    build,
    flutter,
    import_op4,
    sample_names,
    samples,
    study,
)

__all__ = [
    "AseroError",
    "AseroWarning",
    "FileError",
    "Fit",
    "FitError",
    "FlutterError",
    "ImportOp4Error",
    "Model",
    "ModelError",
    "ReduceError",
    "StateSpace",
    "StateSpaceError",
    "StudyError",
    "__version__",
    "build",
    "flutter",
    "import_op4",
    "sample_names",
    "samples",
    "study",
]
