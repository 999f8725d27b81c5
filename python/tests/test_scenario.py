"""Scenario loading, overrides and errors: the command line's messages."""

import subprocess

import pytest
import scree

from conftest import LEDGE, ROOT


def cli_errors(cli, *args):
    r = subprocess.run([str(cli), "check", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    return r.stderr.strip()


def test_override_error_carries_key_value_and_the_cli_message(cli):
    with pytest.raises(scree.ScenarioError) as ei:
        scree.Scenario.load(LEDGE, set={"contact.pp.restitution": 1.5})
    e = ei.value
    assert isinstance(e, ValueError)
    assert e.key == "contact.pp.restitution"
    assert e.value == 1.5
    assert e.location == "--set contact.pp.restitution=1.5"
    assert e.file is None and e.line is None
    assert "out of range" in e.message
    want = cli_errors(cli, LEDGE, "--set", "contact.pp.restitution=1.5")
    assert want == "error: " + str(e)


def test_file_error_carries_the_position(tmp_path, cli):
    text = LEDGE.read_text().replace("mu_s = 0.7", "mu_s = -0.7")
    assert text != LEDGE.read_text()
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(scree.ScenarioError) as ei:
        scree.Scenario.load(p)
    e = ei.value
    line = next(k for k, l in enumerate(text.splitlines(), 1) if "mu_s = -0.7" in l)
    assert e.key == "contact.pp.mu_s"
    assert e.value == -0.7
    assert e.file == str(p)
    assert e.line == line
    assert e.column == text.splitlines()[line - 1].index("-0.7") + 1
    assert e.location == f"{p}:{e.line}:{e.column}"
    assert cli_errors(cli, p) == "error: " + str(e)


def test_every_problem_is_listed(tmp_path, cli):
    p = tmp_path / "two.toml"
    p.write_text(LEDGE.read_text().replace("dt = 1.0e-6", "dt = -1.0").replace("mu_r = 0.1", "mu_r = -1.0"))
    with pytest.raises(scree.ScenarioError) as ei:
        scree.Scenario.load(p)
    e = ei.value
    assert len(e.errors) >= 2
    assert {d["key"] for d in e.errors} >= {"run.dt", "contact.pp.mu_r"}
    assert len(str(e).splitlines()) == len(e.errors)
    assert cli_errors(cli, p) == "\n".join("error: " + l for l in str(e).splitlines())


def test_unknown_key_suggests_and_bare_strings_pass():
    with pytest.raises(scree.ScenarioError) as ei:
        scree.Scenario.load(LEDGE, set={"contact.bendin": "rsr"})
    assert ei.value.key == "contact.bendin"
    assert ei.value.value == "rsr"
    assert "did you mean `bending`" in str(ei.value)
    s = scree.Scenario.load(LEDGE, set={"contact.bending": "rsr", "run.duration": 0.01})
    assert s.resolved["contact"]["bending"] == "rsr"
    assert s.resolved["run"]["duration"] == 0.01
    assert s.overrides == ["contact.bending=rsr", "run.duration=0.01"]
    # the command line's form, a list of KEY=VALUE, is taken too
    s2 = scree.Scenario.load(LEDGE, set=["contact.bending=rsr", "run.duration=0.01"])
    assert s2.to_toml() == s.to_toml()
    # numbers keep their kind, numpy's too; bools and lists become TOML
    import numpy as np

    s3 = scree.Scenario.load(
        LEDGE,
        set={
            "particles.0.count": np.int64(100),
            "run.dt": np.float64(2e-6),
            "contact.twisting": False,
            "run.gravity": [0.0, 0, -9.0],
        },
    )
    r = s3.resolved
    assert r["particles"][0]["count"] == 100 and isinstance(r["particles"][0]["count"], int)
    assert r["run"]["dt"] == 2e-6 and r["contact"]["twisting"] is False
    assert r["run"]["gravity"] == [0.0, 0, -9.0]


def test_one_override_string_is_one_override():
    # a str is one KEY=VALUE, not a sequence of one-letter overrides
    s = scree.Scenario.load(LEDGE, set="run.duration=0.5")
    assert s.overrides == ["run.duration=0.5"]
    assert s.resolved["run"]["duration"] == 0.5


def test_a_missing_file_is_a_scenario_error():
    with pytest.raises(scree.ScenarioError, match="cannot read the scenario file"):
        scree.Scenario.load(ROOT / "no-such.toml")


def test_check_matches_cli_json(cli):
    import json

    r = subprocess.run(
        [str(cli), "check", str(LEDGE), "--json", "--set", "run.duration=0.01"],
        capture_output=True,
        text=True,
        check=True,
    )
    want = json.loads(r.stdout)
    got = scree.Scenario.load(LEDGE, set={"run.duration": 0.01}).check()
    assert got == want
    assert got["particles"] == 1670
    assert 0 < got["dt_fraction"] < 1
