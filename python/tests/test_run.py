"""Runs with outputs: the same bits as the command line; reading them back."""

import json
import subprocess

import numpy as np
import pytest
import scree

from conftest import LEDGE, ROOT, SHORT_LEDGE


def sets_args(sets):
    out = []
    for k, v in sets.items():
        out += ["--set", f"{k}={v}"]
    return out


@pytest.fixture(scope="module")
def both(cli, tmp_path_factory):
    """The short ledge run by the command line and by the module."""
    base = tmp_path_factory.mktemp("runs")
    a, b = base / "cli", base / "py"
    subprocess.run(
        [str(cli), "run", str(LEDGE), "--out", str(a), "--threads", "2", "-q", *sets_args(SHORT_LEDGE)],
        check=True,
    )
    scenario = scree.Scenario.load(LEDGE, set=SHORT_LEDGE)
    run = scree.run(scenario, b, threads=1)
    assert isinstance(run, scree.RunDir)
    return a, b


def files(d):
    return sorted(p.relative_to(d) for p in d.rglob("*") if p.is_file())


def test_same_files_same_bits_as_the_cli(both):
    a, b = both
    assert files(a) == files(b)
    for rel in files(a):
        if rel.name == "summary.json":
            continue  # wall time, rate, threads and the scenario's file path
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for k in ("particles", "steps", "simulated_time", "version", "scenario"):
        assert sa[k] == sb[k], k
    assert (sa["threads"], sb["threads"]) == (2, 1)


def test_stepping_gives_the_frames_bits(both):
    _, b = both
    sim = scree.Simulation(scree.Scenario.load(LEDGE, set=SHORT_LEDGE), threads=2)
    frames = scree.open_run(b).frames
    assert len(frames) == 5
    assert np.allclose(frames.times, [0.0, 0.0005, 0.001, 0.0015, 0.002])
    for f in frames:
        sim.run(until=f.time)
        assert sim.time == f.time
        # the frames are in storage order, as the state
        assert np.array_equal(f.ids, sim.ids)
        assert np.array_equal(f.positions, sim.positions)
        assert np.array_equal(f.velocities, sim.velocities)
        assert np.array_equal(f.angular_velocities, sim.angular_velocities)
        assert np.array_equal(f.radii, sim.radii)


def test_series_summary_analyze(both, cli):
    a, b = both
    run = scree.open_run(b)
    s = run.series
    names = (b / "series.csv").read_text().splitlines()[0].split(",")
    assert list(s.columns) == names
    assert len(s) == 11
    assert s["time"].iloc[-1] == 0.002
    assert s["time"].dtype == np.float64
    assert run.summary["steps"] == 2000 and run.summary["particles"] == 1670
    r = subprocess.run([str(cli), "analyze", str(a), "--json"], capture_output=True, text=True, check=True)
    assert run.analyze() == json.loads(r.stdout)
    assert run.analyze()["case"] == "ledge"
    fr = run.frames
    assert fr.near(0.0011).time == 0.001 and fr[-1].time == 0.002
    assert [f.time for f in fr[1:3]] == [0.0005, 0.001]
    assert fr[0].path.parent.name == "frames" and len(fr[0]) == 1670


def test_series_without_pandas(both, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pandas(name, *args, **kw):
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("no pandas here")
        return real(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    s = scree.open_run(both[1]).series
    assert isinstance(s, dict)
    assert s["time"].dtype == np.float64 and s["time"].shape == (11,)


def test_run_refuses_a_used_directory_and_resumes(both, tmp_path):
    _, b = both
    scenario = scree.Scenario.load(LEDGE, set=SHORT_LEDGE)
    with pytest.raises(ValueError):
        scree.run(scenario, b)
    # continue the finished run further, as `scree resume --until` does
    out = tmp_path / "r"
    scree.run(scenario, out, threads=2)
    run = scree.resume(out, until=0.0025, threads=2)
    assert run.summary["simulated_time"] == 0.0025
    assert run.frames.times[-1] == 0.0025


def test_bare_name_mesh_run_resumes_elsewhere_and_after_its_mesh_moved(tmp_path, monkeypatch):
    case = tmp_path / "case"
    (case / "meshes").mkdir(parents=True)
    src = ROOT / "scenarios"
    (case / "drum.toml").write_text((src / "drum-60-mesh.toml").read_text())
    (case / "meshes" / "drum-60.stl").write_bytes((src / "meshes" / "drum-60.stl").read_bytes())
    monkeypatch.chdir(case)
    scenario = scree.Scenario.load("drum.toml", set={"run.duration": 0.001})
    scree.run(scenario, "out", threads=1)
    monkeypatch.chdir(tmp_path)
    out = case / "out"
    assert scree.resume(out, until=0.0015, threads=1).summary["steps"] == 150
    moved = tmp_path / "moved.stl"
    (case / "meshes" / "drum-60.stl").rename(moved)
    with pytest.raises(ValueError, match="--mesh drum="):
        scree.resume(out, until=0.002, threads=1)
    run = scree.resume(out, until=0.002, threads=1, meshes={"drum": moved})
    assert run.summary["steps"] == 200
