"""Bad input found by a new-user review: each is exit 2 with the file and a fix, before any work is done."""

import shutil
import textwrap
from pathlib import Path

import pytest

from tamp.cli import main
from tamp.kinds import register_kind

ROOT = Path(__file__).resolve().parents[2]
SHOE = ROOT / "domains" / "shoe_fitting"


@pytest.mark.parametrize("flag", ["--trace", "--snapshots", "--profile-dir"])
def test_an_output_path_inside_a_file_is_refused_before_the_run(tmp_path, capsys, flag):
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    extra = ["--person", "zed"] if flag == "--profile-dir" else []
    world = ["--world", "sim"] if flag == "--snapshots" else ["--world", "symbolic"]
    assert main(["run", str(SHOE / "domain.yaml"), *world, flag, str(blocker / "out"), *extra]) == 2
    out, err = capsys.readouterr()
    assert "is a file" in err and "Traceback" not in err
    assert "result:" not in out  # nothing ran


def test_an_output_folder_that_cannot_be_created_is_refused_before_the_run(capsys):
    # /proc refuses new folders even to root, whose permission bits would say yes
    assert main(["run", str(SHOE / "domain.yaml"), "--world", "symbolic", "--trace", "/proc/no_such_folder/t.jsonl"]) == 2
    out, err = capsys.readouterr()
    assert "cannot write in /proc/no_such_folder" in err and "Traceback" not in err
    assert "result:" not in out


def test_a_kind_that_crashes_while_loading_is_bad_input(tmp_path, capsys):
    class Crashing:
        name = "crashing"
        worlds = ()

        def load(self, node, source):
            raise ValueError("bad target")

    register_kind("crashing", Crashing)
    (tmp_path / "domain.yaml").write_text("domain: x\nkind: crashing\n")
    assert main(["validate", str(tmp_path / "domain.yaml")]) == 2
    err = capsys.readouterr().err
    assert "kind 'crashing' failed to read this file: ValueError: bad target" in err and "Traceback" not in err


def test_a_scenario_without_expect_is_reported_as_a_scenario(tmp_path, capsys):
    (tmp_path / "scenarios").mkdir()
    path = tmp_path / "scenarios" / "s.yaml"
    path.write_text(f"name: s\ndomain: {SHOE / 'domain.yaml'}\nexpects: {{goal: reached}}\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'expect'" in err and "types:" not in err


def test_a_broken_domain_is_reported_once_not_once_per_user(tmp_path, capsys):
    copy = tmp_path / "shoe"
    shutil.copytree(SHOE, copy, ignore=shutil.ignore_patterns("cache", "scenarios"))
    text = (copy / "domain.yaml").read_text()
    (copy / "domain.yaml").write_text(text.replace("reward: -1", "reward: 5", 1))
    assert main(["validate", str(copy)]) == 2
    out, err = capsys.readouterr()
    assert err.count("domain.yaml:") == 1 and out.count("skip ") == len(list((copy / "users").glob("*.yaml")))


@pytest.mark.parametrize("expect, message", [
    ("{goal: reached, replans: {min: 3, max: 1}}", "min not above max"),
    ("{goal: reached, steps: {min: -2}}", "min not above max"),
    ("{goal: reached, steps: {max: true}}", "min not above max"),
    ("{}", "checks nothing"),
])
def test_scenario_expectations_that_cannot_hold_or_check_nothing(tmp_path, capsys, expect, message):
    path = tmp_path / "s.yaml"
    path.write_text(f"name: s\ndomain: {SHOE / 'domain.yaml'}\nexpect: {expect}\n")
    assert main(["validate", str(path)]) == 2
    assert message in capsys.readouterr().err


def test_checks_a_kind_cannot_answer_are_refused(tmp_path, capsys):
    backpack = ROOT / "domains" / "backpack" / "domain.yaml"
    path = tmp_path / "s.yaml"
    path.write_text(textwrap.dedent(f"""\
        name: s
        domain: {backpack}
        expect: {{goal: reached, speeds: [quick]}}
    """))
    assert main(["validate", str(path)]) == 2
    assert "has no speed preference" in capsys.readouterr().err
