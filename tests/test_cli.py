"""The command line, run as a user would."""

import subprocess
import sys

import numpy as np
import pytest

from otmesh.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "otmesh", *args], capture_output=True, text=True)


def test_mesh_command_saves_and_plots(tmp_path):
    out, png = tmp_path / "ring.npz", tmp_path / "ring.png"
    r = run(
        "mesh",
        "--density",
        "ring",
        "--alpha1",
        "10",
        "--alpha2",
        "200",
        "--a",
        "0.25",
        "--n",
        "60",
        "--bc",
        "neumann",
        "--out",
        str(out),
        "--plot",
        str(png),
    )
    assert r.returncode == 0, r.stderr
    assert "converged" in r.stdout and "min cell area" in r.stdout and "Newton steps" in r.stdout
    f = np.load(out, allow_pickle=False)
    assert f["x"].shape == (60, 60) and f["y"].shape == (60, 60)
    for key in ("xi", "eta", "phi", "theta", "history"):
        assert key in f.files
    assert abs(float(f["theta"]) - 1.31416) < 5e-5
    assert png.stat().st_size > 1000


def test_help_and_errors():
    r = run("--help")
    assert r.returncode == 0 and "mesh" in r.stdout
    r = run("mesh", "--help")
    assert r.returncode == 0 and "--density" in r.stdout and "examples" in r.stdout
    r = run("mesh", "--density", "ringg")
    assert r.returncode == 2 and "invalid choice" in r.stderr
    r = run("mesh", "--bc", "nuemann", "--n", "9")
    assert r.returncode == 2 and "not recognised" in r.stderr
    r = run("mesh", "--n", "2")
    assert r.returncode == 2 and "at least 3" in r.stderr


def test_output_paths_are_checked_before_the_solve(tmp_path):
    # each is one line on stderr, exit code 2, no traceback, and nothing solved (n = 2049 would
    # take seconds; these return at once)
    cases = [
        (["--out", str(tmp_path / "missing" / "m.vtu")], "does not exist"),
        (["--out", str(tmp_path)], "is a folder"),
        (["--out", str(tmp_path / "m.unknown")], "unknown mesh file suffix"),
        (["--plot", str(tmp_path / "missing" / "m.png")], "does not exist"),
        (["--n", "1000000"], "GiB"),
    ]
    for extra, words in cases:
        args = ["mesh", "--n", "2049", *extra] if "--n" not in extra else ["mesh", *extra]
        r = run(*args)
        assert r.returncode == 2, (extra, r.stderr)
        assert words in r.stderr and "Traceback" not in r.stderr
        assert r.stderr.count("\n") == 1


def test_mixed_bc_sinusoid():
    r = run("mesh", "--density", "sinusoid", "--n", "41", "--bc", "periodic,neumann")
    assert r.returncode == 0, r.stderr
    assert "bc=periodic,neumann" in r.stdout


def test_mesh_of_a_density_file_and_a_callable(tmp_path, capsys):
    import numpy as np

    x, y = np.meshgrid(np.linspace(0, 2, 41), np.linspace(0, 1, 21), indexing="ij")
    np.save(tmp_path / "rho.npy", 1 + 20 * np.exp(-100 * ((x - 0.7) ** 2 + (y - 0.4) ** 2)))
    (tmp_path / "dens.py").write_text("import numpy as np\n\ndef rho(x, y):\n    return 1 + 5 * np.exp(-50 * x * x)\n")
    out = tmp_path / "m.npz"
    assert (
        main(
            [
                "mesh",
                "--density-file",
                str(tmp_path / "rho.npy"),
                "--domain",
                "0",
                "2",
                "0",
                "1",
                "--n",
                "33",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "file" in capsys.readouterr().out and out.exists()
    assert main(["mesh", "--density-callable", f"{tmp_path / 'dens.py'}:rho", "--n", "17"]) == 0
    assert "converged" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args,message",
    [
        (["--density-callable", "no_such_module_xyz:rho"], "cannot import module 'no_such_module_xyz'"),
        (["--density-callable", "os:no_such_name"], "'os' has no 'no_such_name'"),
        (["--density-callable", "rho"], "MODULE:FUNCTION"),
        (["--density-file", "/nonexistent/rho.npy"], "no such file"),
    ],
)
def test_user_density_errors(args, message, capsys):
    with pytest.raises(SystemExit) as e:
        main(["mesh", *args, "--n", "9"])
    assert e.value.code == 2 and message in capsys.readouterr().err
