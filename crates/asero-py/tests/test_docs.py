"""docs/python.md's worked example runs as written: its ```python blocks, in order, in
one namespace (python-control is needed, as the example uses it)."""

import re

from conftest import ROOT


def test_the_worked_example_runs(capsys):
    text = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python block"
    namespace = {}
    for code in blocks:
        exec(compile(code, "docs/python.md", "exec"), namespace)
    out = capsys.readouterr().out
    # The example prints the flutter point it finds (the typical section's, by the state-space method).
    assert namespace["res"]["flutter"], out
    assert namespace["sys"].nstates == namespace["ss"].shape[0]
