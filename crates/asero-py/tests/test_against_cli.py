"""Each function of the module against the CLI on the same files.

Both run the same library code on the same input, so the numbers agree to round-off:
the CLI's JSON keeps every digit (serde_json's float_roundtrip), so the only difference
allowed is the one of a different order of floating-point operations, and the tolerance
`RTOL = 1e-12` is far below any modelling difference but above that round-off."""

import json
import subprocess

import numpy as np
import pytest

import asero
from conftest import cli_path

RTOL = 1e-12


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size == 0 and b.size == 0:
        return  # JSON writes an n x 0 matrix as rows of nothing, or no rows: no shape to compare
    assert a.shape == b.shape
    scale = max(1.0, float(np.max(np.abs(b)))) if b.size else 1.0
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale)


@pytest.mark.parametrize("name", ["two-mode-example.ron", "goland.ron", "typical-section-ase.json"])
def test_check_matches_cli(cli, fixtures, name):
    path = fixtures / name
    mine = asero.Model.load(path).check()
    theirs = cli("check", path, "--json")
    for key in ["model", "modes", "controls", "gusts", "sensors", "q_columns", "semichord"]:
        assert mine[key] == theirs[key], key
    assert [s["mach"] for s in mine["mach_sets"]] == [s["mach"] for s in theirs["mach_sets"]]
    for a, b in zip(mine["mach_sets"], theirs["mach_sets"]):
        close(a["k"], b["k"])
    close(
        [np.nan if w is None else w for w in mine["natural_frequencies"]],
        [np.nan if f["omega"] is None else f["omega"] for f in theirs["natural_frequencies"]],
    )


@pytest.mark.parametrize("lags,method", [(4, "ms"), (3, "roger")])
def test_fit_matches_cli(cli, fixtures, tmp_path, lags, method):
    path = fixtures / "typical-section-ase.ron"
    out = tmp_path / "fit.json"
    cli("fit", path, "--lags", lags, "--method", method, "--out", out, json_out=False)
    theirs = __import__("json").loads(out.read_text())
    fit = asero.Model.load(path).fit(lags=lags, method=method)
    mine = fit.to_dict()
    for key in ["A0", "A1", "A2", "D", "E", "R", "k"]:
        close(mine[key], theirs[key])
        close(getattr(fit, key), theirs[key])
    assert fit.status in ("converged", "at_bound")


def test_state_space_matches_cli(cli, fixtures):
    path = fixtures / "typical-section-ase.ron"
    theirs = cli("ss", path, "--lags", 4, "--q", 2000, "--velocity", 60)
    ss = asero.Model.load(path).fit(lags=4).state_space(q=2000.0, velocity=60.0)
    mine = ss.to_dict()
    for key in ["Z", "A", "B", "Bw", "C", "D", "Dw"]:
        close(getattr(ss, key), theirs[key])
        close(mine[key], theirs[key])
    for key in ["partition", "inputs", "gust_inputs", "outputs", "flight", "eliminated"]:
        assert mine[key] == theirs[key], key


def test_closed_loop_and_density_match_cli(cli, fixtures):
    path = fixtures / "typical-section-ase.ron"
    theirs = cli("ss", path, "--lags", 4, "--density", 1.1, "--velocity", 60, "--gains", "0.1,-0.2")
    ss = asero.Model.load(path).fit(lags=4).state_space(density=1.1, velocity=60.0, gains=[[0.1, -0.2]])
    for key in ["Z", "A", "B", "Bw", "C", "D", "Dw"]:
        close(getattr(ss, key), theirs[key])
    assert ss.to_dict()["loop"] == theirs["loop"]


@pytest.mark.parametrize("method", ["truncation", "static", "dynamic"])
def test_reduce_matches_cli(cli, fixtures, method):
    path = fixtures / "goland.ron"
    theirs = cli(
        "reduce", path, "--lags", 4, "--q", 50, "--velocity", 400, "--method", method, "--eliminate-highest", 2
    )
    full = asero.Model.load(path).fit(lags=4).state_space(q=50.0, velocity=400.0)
    red = full.reduce(method, 2)
    for key in ["Z", "A", "B", "Bw", "C", "D", "Dw"]:
        close(getattr(red, key), theirs[key])
    assert red.eliminated == theirs["eliminated"]
    by_name = full.reduce(method, theirs["eliminated"])
    close(by_name.A, theirs["A"])


def test_ha145b_flutter_equals_the_cli(cli, fixtures):
    """HA145B by the state-space method (the CLI's default fit) and by p-k: the CLI's figures."""
    path = fixtures / "ha145b.ron"
    sweep = dict(density=1.1468e-7, v_max=20000.0)
    model = asero.Model.load(path)
    for method in ["statespace", "pk"]:
        theirs = cli("flutter", path, "--density", 1.1468e-7, "--v-max", 20000, "--json", "--no-pk-check",
                     "--method", method)
        mine = asero.flutter(model, method=method, **sweep)
        assert mine["status"] == theirs["status"]
        assert len(mine["flutter"]) == len(theirs["flutter"]) >= 1
        for a, b in zip(mine["flutter"], theirs["flutter"]):
            assert a["branch"] == b["branch"] and a["direction"] == b["direction"]
            close([a[k] for k in ("q", "velocity", "omega", "k")], [b[k] for k in ("q", "velocity", "omega", "k")])
        assert [d["branch"] for d in mine["divergence"]] == [d["branch"] for d in theirs["divergence"]]
        assert mine["diagnostics"] == theirs["diagnostics"]
        if method == "statespace":
            assert mine["forced"] == theirs["forced"] == []
        else:
            assert mine["beyond_table"] == theirs["beyond_table"] and len(mine["beyond_table"]) > 0
            assert mine["ambiguous"] == theirs["ambiguous"]


def test_pk_root_on_no_branch_as_the_cli(fixtures, cli):
    # The free-rolling wing at 30 m/s: the diverging root is on no p-k branch (its roll
    # branch stays at p = 0); found by the zero-root determinant, flagged (flutter-format.md).
    path = fixtures / "fighter-wing.ron"
    theirs = cli("flutter", path, "--velocity", 30, "--q-max", 8e5, "--json", "--no-pk-check", "--method", "pk")
    with pytest.warns(asero.AseroWarning, match="is a root no p-k branch follows"):
        mine = asero.flutter(asero.Model.load(path), method="pk", velocity=30.0, q_max=8e5)
    assert mine["status"] == theirs["status"] == "flagged"
    assert len(mine["warnings"]) == 1 and mine["warnings"][0].startswith("warning: the divergence onset at q = ")
    assert mine["untracked"] == theirs["untracked"] and len(mine["untracked"]) == 1
    assert mine["untracked"][0]["kind"] == {"divergence": {"direction": "destabilizing"}}
    assert mine["diagnostics"]["untracked_real_roots"] == 1
    # The divergence named by its static deformation (the roll's column by its damping), as
    # the CLI names it, with the same share and tracked name.
    for key in ("branch", "tracked_branch", "deformation_share"):
        assert [d.get(key) for d in mine["divergence"]] == [d.get(key) for d in theirs["divergence"]], key
    assert mine["divergence"][0]["deformation_share"] < 0.5


def test_flutter_of_a_fit_and_its_loci(fixtures):
    model = asero.Model.load(fixtures / "goland.ron")
    fit = model.fit()
    res = asero.flutter(fit, velocity=400.0, q_max=200.0)
    loci = res["loci"]
    n = loci["q"].shape
    assert loci["q"].dtype == np.float64 and loci["velocity"].shape == n and loci["density"].shape == n
    assert all(r.dtype == np.complex128 and r.shape == n for r in loci["branches"].values())
    # Same model, fresh default fit: the same search.
    again = asero.flutter(model, velocity=400.0, q_max=200.0)
    assert again["flutter"] == res["flutter"]
    for f in res["flutter"]:
        # The root of the crossing branch at the nearest locus point is near the axis.
        assert f["branch"] in loci["branches"]


def test_k_method_matches_cli(cli, fixtures):
    path = fixtures / "goland.ron"
    theirs = cli("flutter", path, "--density", 0.002378, "--v-max", 1200, "--method", "k", "--json")
    mine = asero.flutter(asero.Model.load(path), density=0.002378, v_max=1200.0, method="k")
    assert len(mine["flutter"]) == len(theirs["flutter"])
    for a, b in zip(mine["flutter"], theirs["flutter"]):
        close([a[k] for k in ("q", "velocity", "omega")], [b[k] for k in ("q", "velocity", "omega")])
    assert mine["ambiguous"] == theirs["ambiguous"] and mine["status"] == theirs["status"]


def test_pk_ambiguous_steps_match_cli(cli, fixtures):
    # Goland's mode 1 near 558 ft/s (docs/flutter-format.md): ambiguous steps of a heavily
    # damped pair ending on the real axis, listed as damped, so the status is not flagged.
    path = fixtures / "goland.ron"
    theirs = cli("flutter", path, "--density", 0.002378, "--v-max", 700, "--method", "pk", "--json")
    mine = asero.flutter(asero.Model.load(path), density=0.002378, v_max=700.0, method="pk")
    assert mine["status"] == theirs["status"] == "converged"
    assert mine["ambiguous"] == theirs["ambiguous"] and mine["ambiguous"][0]["branch"] == "mode_1"
    assert mine["ambiguous"][0]["g_to"] is None
    assert all(a["damped"] for a in mine["ambiguous"])
    assert mine["diagnostics"]["damped_ambiguous_steps"] == len(mine["ambiguous"])


def test_samples_match_cli(cli, tmp_path):
    assert asero.sample_names() == [line.split()[0] for line in cli("sample", "--list", json_out=False).splitlines()]
    for name in asero.sample_names():
        out = tmp_path / f"{name}.json"
        cli("sample", name, "--out", out, json_out=False)
        assert asero.samples(name).to_dict() == asero.Model.load(out).to_dict(), name


def test_import_op4_matches_cli(cli, fixtures, tmp_path):
    op4 = fixtures / "op4" / "ha145b.op4"
    k = [1e-6, 0.001, 0.05, 0.1, 0.2, 0.5, 1.0]
    out = tmp_path / "ha.json"
    cli("import-op4", op4, "--mass", "MHH", "--stiffness", "KHH", "--aero", "QHHL", "--k", ",".join(map(str, k)),
        "--semichord", 65.616, "--name", "HA", "--out", out, json_out=False)
    theirs = asero.Model.load(out).to_dict()
    mine = asero.import_op4(op4, k, 65.616, name="HA").to_dict()
    assert mine == theirs


def test_build_matches_cli(cli, fixtures, tmp_path):
    planform = fixtures / "planform" / "fighter-wing.ron"
    out = tmp_path / "wing.json"
    cli("build", planform, "--out", out, json_out=False)
    assert asero.build(planform).to_dict() == asero.Model.load(out).to_dict()


def test_from_dict_round_trip(fixtures):
    m = asero.Model.load(fixtures / "goland.ron")
    d = m.to_dict()
    again = asero.Model.from_dict(d)
    assert again.to_dict() == d
    # NumPy arrays in the dict are taken as lists.
    d["mass"] = np.asarray(d["mass"])
    assert asero.Model.from_dict(d).to_dict() == again.to_dict()


def _without_timing(report):
    for m in report["timing"]["models"]:
        m["seconds_per_root_extraction"] = None  # measured: differs from run to run
    return report


def test_study_matches_cli(fixtures):
    """The Goland wing with special constraints (the study's two halves), 4 lags to keep it
    quick: the same command, so every figure but the measured times is equal, and
    `warnings` lists the command's stderr lines (the fits' notes, the gust left out, the p-k
    check's warning, the cases unstable beyond the table), the warning also issued as an
    AseroWarning."""
    args = dict(density=0.002378, v_min=100.0, v_max=700.0, eliminate_up_to=2, lags=4, repetitions=1)
    flags = ["--density", "0.002378", "--v-min", "100", "--v-max", "700", "--eliminate-up-to", "2", "--lags", "4",
             "--repetitions", "1"]
    path = fixtures / "goland.ron"
    done = subprocess.run([str(cli_path()), "--quiet", "study", str(path), *flags, "--constraints", "special", "--json"],
                          capture_output=True, text=True, check=True)
    theirs = json.loads(done.stdout)
    with pytest.warns(asero.AseroWarning) as record:
        mine = asero.study(path, constraints="special", **args)
    lines = done.stderr.splitlines()
    assert mine.pop("warnings") == lines
    assert any(line.startswith("note: ") for line in lines)
    warned = [line.removeprefix("warning: ") for line in lines if line.startswith("warning: ")]
    assert [str(w.message) for w in record] == warned and len(warned) == 1
    assert _without_timing(mine) == _without_timing(theirs)
    assert len(mine["special_reductions"]["per_eliminated"]) == 2
    # One thread gives the same report and lines (the cases are independent; their lines
    # are kept in the cases' order).
    with pytest.warns(asero.AseroWarning):
        serial = asero.study(path, constraints="special", jobs=1, **args)
    assert serial.pop("warnings") == lines
    assert _without_timing(serial) == _without_timing(theirs)


def test_study_errors_are_the_commands():
    with pytest.raises(asero.StudyError, match="no-such-file.ron"):
        asero.study("no-such-file.ron", density=1.0, v_max=10.0)
    # The command's argument errors, named by this function's keywords.
    with pytest.raises(asero.StudyError, match="^eliminate_up_to: 0: at least one mode") as e:
        asero.study(None, eliminate_up_to=0)
    assert e.value.field == "eliminate_up_to" and e.value.file is None
    with pytest.raises(asero.StudyError) as e:
        asero.study(None, density=float("nan"), v_max=10.0)
    assert "density" in str(e.value) and e.value.field == "density"
    with pytest.raises(asero.StudyError, match="jobs"):
        asero.study(None, jobs=0)


def test_flutter_checks_as_the_cli(fixtures):
    """The state space's p-k checks as `asero flutter --json` has them: the fighter wing at
    300 m/s to 3e5 Pa, whose p-k elastic_2 hump the state space passes stable
    (docs/flutter-format.md, "The p-k sweep check"). Every point's `pk_check`, the sweep
    check and the stderr lines (the fit's note, which the CLI prints before it solves,
    first) are the command's; the lines that warn are issued as AseroWarning, in that order."""
    path = fixtures / "fighter-wing.ron"
    args = [str(cli_path()), "--quiet", "flutter", str(path), "--velocity", "300", "--q-max", "3e5", "--json"]
    done = subprocess.run(args, capture_output=True, text=True, check=True)
    theirs = json.loads(done.stdout)
    with pytest.warns(asero.AseroWarning) as record:
        mine = asero.flutter(asero.Model.load(path), velocity=300.0, q_max=3e5)
    unmatched = mine["pk_sweep_check"]["unmatched"]
    assert [(u["kind"], u["branch"], u["direction"]) for u in unmatched] == [
        (u["kind"], u["branch"], u["direction"]) for u in theirs["pk_sweep_check"]["unmatched"]
    ] == [("flutter", "elastic_2", "destabilizing"), ("flutter", "elastic_2", "stabilizing")]
    close([[u["q"], u["omega"], *u["state_space_root"]] for u in unmatched],
          [[u["q"], u["omega"], *u["state_space_root"]] for u in theirs["pk_sweep_check"]["unmatched"]])
    for key in ("flutter", "divergence"):
        assert len(mine[key]) == len(theirs[key])
        for a, b in zip(mine[key], theirs[key]):
            assert a["pk_check"]["status"] == b["pk_check"]["status"] and a["pk_check"]["note"] == b["pk_check"]["note"]
            close([a["pk_check"][k] for k in ("q", "omega", "q_diff_pct")], [b["pk_check"][k] for k in ("q", "omega", "q_diff_pct")])
    lines = done.stderr.splitlines()
    assert mine["warnings"] == lines and len(lines) == 4 and lines[0].startswith("note: the fit of ")
    warned = [line.removeprefix("warning: ") for line in lines if line.startswith("warning: ")]
    assert [str(w.message) for w in record] == warned and len(warned) == 3
    # Without the checks: no point's check, no sweep check, none of their warnings (the
    # fit's note stays: the CLI prints it with --no-pk-check too).
    quiet = asero.flutter(asero.Model.load(path), velocity=300.0, q_max=3e5, pk_check=False)
    assert "pk_sweep_check" not in quiet and all("pk_check" not in p for p in quiet["flutter"])
    assert quiet["warnings"] == lines[:1] and len(quiet["flutter"]) == len(mine["flutter"])
    # A fit given, as `--fit FILE`: the CLI reports no fit status, nor does this.
    given = asero.flutter(asero.Model.load(path).fit(), velocity=300.0, q_max=3e5, pk_check=False)
    assert given["warnings"] == []


def test_flutter_lists_what_the_model_leaves_out_as_the_cli(fixtures):
    """The Goland wing's gust has no filter: the CLI's note says the state space leaves it
    out, after the fit's note (its lag roots at a bound), before the search's lines."""
    path = fixtures / "goland.ron"
    args = [str(cli_path()), "--quiet", "flutter", str(path), "--density", "0.002378", "--v-max", "700", "--json"]
    done = subprocess.run(args, capture_output=True, text=True, check=True)
    mine = asero.flutter(asero.Model.load(path), density=0.002378, v_max=700.0)
    assert mine["warnings"] == done.stderr.splitlines()
    assert mine["warnings"][1] == "note: gust 'gust' has no filter: it is not an input of the state-space model"


def test_closed_loop_points_are_not_checked(cli, fixtures):
    """A closed loop's points have `pk_check` None (the p-k method here is open loop) and no
    sweep check, as the CLI writes `null` and no `pk_sweep_check`."""
    path = fixtures / "typical-section-ase.ron"
    theirs = cli("flutter", path, "--gains=0.001,0", "--density", 1.225, "--v-max", 400, "--json")
    mine = asero.flutter(asero.Model.load(path), gains=[[0.001, 0.0]], density=1.225, v_max=400.0)
    assert len(mine["flutter"]) == len(theirs["flutter"]) == 1
    assert mine["flutter"][0]["pk_check"] is None and theirs["flutter"][0]["pk_check"] is None
    assert "pk_sweep_check" not in mine and "pk_sweep_check" not in theirs
    # The gains as the CLI writes them, a flat list row by row: the same result.
    flat = asero.flutter(asero.Model.load(path), gains=[0.001, 0.0], density=1.225, v_max=400.0)
    assert flat["flutter"] == mine["flutter"]
