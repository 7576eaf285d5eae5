"""--dynamics is for simulated worlds: elsewhere it is bad input (exit 2, a message, no traceback)."""

from pathlib import Path

from tamp.cli import main

SHOE_DIR = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting"


def test_dynamics_needs_a_simulated_world(capsys):
    assert main(["run", str(SHOE_DIR / "domain.yaml"), "--world", "symbolic", "--dynamics"]) == 2
    err = capsys.readouterr().err
    assert "--dynamics" in err and "Traceback" not in err
