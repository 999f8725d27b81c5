"""Simulation: state arrays (dtypes, shapes, read-only, views), stepping,
contacts, checkpoints."""

import numpy as np
import pytest
import scree

from conftest import LEDGE


@pytest.fixture(scope="module")
def scenario():
    return scree.Scenario.load(LEDGE, set={"run.duration": 0.002})


def test_state_arrays_dtypes_shapes_readonly(scenario):
    sim = scree.Simulation(scenario, threads=2)
    n = len(sim)
    assert n == 1670
    for name in ("positions", "velocities", "angular_velocities", "forces", "torques"):
        a = getattr(sim, name)
        assert a.shape == (n, 3) and a.dtype == np.float64, name
        assert a.flags.c_contiguous and not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[0, 0] = 1.0
    for name in ("radii", "masses"):
        a = getattr(sim, name)
        assert a.shape == (n,) and a.dtype == np.float64
    assert sim.ids.dtype == np.uint32 and sim.ids.shape == (n,)
    assert sorted(sim.ids.tolist()) == list(range(n))
    assert np.all((sim.radii >= 0.003) & (sim.radii <= 0.005))
    # zero-copy: the same array until the state changes
    assert sim.positions is sim.positions
    assert sim.time == 0.0 and sim.steps == 0 and sim.dt == 1e-6


def test_a_kept_view_shows_its_time_and_stays_valid(scenario):
    sim = scree.Simulation(scenario, threads=2)
    x0 = sim.positions
    v0 = sim.velocities[:10]  # a slice keeps its base alive
    before = x0.copy()
    assert sim.step(200) == 200
    assert sim.steps == 200 and sim.time == pytest.approx(2e-4)
    x1 = sim.positions
    assert x1 is not x0
    assert np.array_equal(x0, before)  # detached, unchanged
    assert not np.array_equal(x1, x0)  # the particles fall
    assert np.all(x1[:, 2] < x0[:, 2])
    assert np.array_equal(v0, np.zeros((10, 3)))
    del sim
    # the views outlive the simulation
    assert np.array_equal(x0, before) and x1.sum() != 0.0


def test_run_until_and_step_counts(scenario):
    sim = scree.Simulation(scenario, threads=1)
    assert sim.run(until=3e-4) == 300
    assert sim.steps == 300
    assert sim.run(until=1e-4) == 0
    assert sim.step(0) == 0
    assert sim.run() == 1700  # to run.duration


def test_run_refuses_what_resume_until_refuses(scenario):
    # a time before the start, not a number, or past 2^53 steps is refused
    sim = scree.Simulation(scenario, threads=1)
    for bad in (-1.0, float("nan"), float("inf"), 1e300):
        with pytest.raises(ValueError, match="must be a time in seconds from 0 to"):
            sim.run(until=bad)
    assert sim.steps == 0
    # the start itself is a time the run is at: no step
    assert sim.run(until=0.0) == 0


def test_threads_give_the_same_bits(scenario):
    a = scree.Simulation(scenario, threads=1)
    b = scree.Simulation(scenario, threads=2)
    assert a.threads == 1 and b.threads == 2
    a.step(300)
    b.step(300)
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.angular_velocities, b.angular_velocities)


def test_contacts_balance_the_springs(tmp_path):
    # 120 particles landed on the ledge's centre
    sets = {
        "run.dt": 2e-6,
        "particles.0.count": 120,
        "particles.0.region.min": [-0.03, 0.005, 0.106],
        "particles.0.region.max": [0.03, 0.035, 0.2],
    }
    sim = scree.Simulation(scree.Scenario.load(LEDGE, set=sets), threads=2)
    sim.run(until=0.2)
    c = sim.contacts()
    m = len(c["overlap"])
    assert m > 30
    assert c["ids"].shape == (m, 2) and c["ids"].dtype == np.uint32
    assert np.all(c["ids"][:, 0] < c["ids"][:, 1])
    assert c["normal"].shape == (m, 3) and c["force"].shape == (m, 3)
    assert np.all(c["overlap"] > 0)
    assert np.allclose(np.linalg.norm(c["normal"], axis=1), 1.0)
    # the normal elastic part pushes i away from j: kn d along -n
    fn = -np.einsum("ij,ij->i", c["force"], c["normal"])
    assert np.allclose(fn, 64000.0 * c["overlap"], rtol=1e-6)
    # the pair positions agree with the state
    index = {int(i): k for k, i in enumerate(sim.ids)}
    x, r = sim.positions, sim.radii
    i = [index[int(a)] for a in c["ids"][:, 0]]
    j = [index[int(b)] for b in c["ids"][:, 1]]
    d = r[i] + r[j] - np.linalg.norm(x[j] - x[i], axis=1)
    assert np.allclose(d, c["overlap"], rtol=1e-9, atol=1e-15)
    assert sim.contact_count >= m


def test_checkpoint_and_resume_are_bit_identical(scenario, tmp_path):
    a = scree.Simulation(scenario, threads=2)
    a.step(400)
    path = tmp_path / "ck.bin"
    a.checkpoint(path)
    b = scree.Simulation.resume(path, threads=1)
    assert b.steps == 400 and b.time == a.time
    a.step(300)
    b.step(300)
    for name in ("positions", "velocities", "angular_velocities", "forces"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    with pytest.raises(ValueError, match="cannot be used"):
        scree.Simulation.resume(tmp_path / "missing.bin")


def test_resume_reads_a_moved_mesh_with_the_same_bits(tmp_path):
    from conftest import ROOT

    mesh = tmp_path / "drum.stl"
    mesh.write_bytes((ROOT / "scenarios" / "meshes" / "drum-60.stl").read_bytes())
    text = (ROOT / "scenarios" / "drum-60-mesh.toml").read_text()
    (tmp_path / "drum.toml").write_text(text.replace("meshes/drum-60.stl", "drum.stl"))
    a = scree.Simulation(scree.Scenario.load(tmp_path / "drum.toml"), threads=1)
    a.step(50)
    ck = tmp_path / "ck.bin"
    a.checkpoint(ck)
    moved = tmp_path / "moved.stl"
    mesh.rename(moved)
    with pytest.raises(ValueError, match='meshes=\\{"drum"'):
        scree.Simulation.resume(ck)
    b = scree.Simulation.resume(ck, threads=1, meshes={"drum": moved})
    a.step(50)
    b.step(50)
    assert np.array_equal(a.positions, b.positions)
