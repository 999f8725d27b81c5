"""Checked stepping: the blow-up checks of `scree run` from Python."""

import re
import subprocess

import pytest
import scree

from conftest import LEDGE

# dt at 0.79 of the critical time: the ledge's first impacts overlap too deep
HUGE_DT = {"run.dt": 1e-4, "run.allow_large_dt": True, "run.duration": 0.2}


def test_a_blow_up_raises_with_the_check_and_the_step_the_cli_names(cli, tmp_path):
    o = subprocess.run(
        [str(cli), "run", str(LEDGE), "--out", str(tmp_path / "run"), "-q",
         *sum((["--set", f"{k}={str(v).lower()}"] for k, v in HUGE_DT.items()), [])],
        capture_output=True,
        text=True,
    )
    assert o.returncode == 3, o.stderr
    cli_step = int(re.search(r"blow-up at step (\d+)", o.stderr).group(1))
    sim = scree.Simulation(scree.Scenario.load(LEDGE, set=HUGE_DT), threads=1)
    with pytest.raises(scree.BlowUpError) as e:
        sim.step(2000, checked=True)
    assert e.value.check == "max_overlap_ratio"
    assert e.value.step == cli_step == sim.steps
    assert e.value.time == sim.time
    msg = str(e.value)
    assert f"blow-up at step {cli_step} " in msg and "checks.max_overlap_ratio" in msg, msg
    assert "dt too large" in msg, msg
    # the state is that of the failing step: checked stepping goes on failing
    with pytest.raises(scree.BlowUpError):
        sim.step(1, checked=True)


def test_unchecked_stepping_runs_through():
    sim = scree.Simulation(scree.Scenario.load(LEDGE, set=HUGE_DT), threads=1)
    assert sim.step(600) == 600
    assert sim.max_overlap_ratio > 0.5


def test_checked_run_of_a_sound_scenario(ledge_sets):
    sim = scree.Simulation(scree.Scenario.load(LEDGE, set=ledge_sets), threads=1)
    assert sim.run(until=0.0005, checked=True) == 500
    assert sim.step(100, checked=True) == 100
