"""`scree.reproduce`: the paper's matrix from Python, the same files and
bits as `scree reproduce` with the same arguments."""

import json
import re
import subprocess

import pytest
import scree

# eight combinations of a 60-particle drum for 2,000 steps, three frames each
SETS = ["particles.0.count=60", "output.frame_interval=0.01"]
DURATION = 0.02


def files(d):
    return sorted(p.relative_to(d) for p in d.rglob("*") if p.is_file())


def without_wall_times(report):
    for c in report["combinations"]:
        c.pop("wall_seconds")
    return report


@pytest.fixture(scope="module")
def both(cli, tmp_path_factory):
    base = tmp_path_factory.mktemp("reproduce")
    a, b = base / "cli", base / "py"
    args = [str(cli), "reproduce", "drum-60", "--out", str(a), "--duration", str(DURATION), "-q"]
    for s in SETS:
        args += ["--set", s]
    subprocess.run(args + ["--jobs", "2"], check=True)
    report = scree.reproduce("drum-60", b, duration=DURATION, set=SETS, jobs=1)
    return a, b, report


def test_same_files_same_bits_as_the_cli(both):
    a, b, _ = both
    assert files(a) == files(b)
    assert len([f for f in files(a) if f.name == "series.csv"]) == 8
    for rel in files(a):
        if rel.name in ("summary.json", "report.json", "report.md"):
            continue  # wall times
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    ra, rb = (json.loads((d / "report.json").read_text()) for d in (a, b))
    assert without_wall_times(ra) == without_wall_times(rb)
    # the run-time column of the table is the only difference
    strip = lambda d: re.sub(r" [0-9.]+ \|$", "", (d / "report.md").read_text(), flags=re.M)
    assert strip(a) == strip(b)


def test_returns_the_report(both):
    _, b, report = both
    assert report == json.loads((b / "report.json").read_text())
    assert report["case"] == "drum-60" and report["duration"] == DURATION
    assert report["overrides"] == SETS
    assert [c["name"] for c in report["combinations"]][:2] == ["nrd-ssr-twist", "nrd-ssr-notwist"]


def test_refuses_a_used_directory_and_redoes_the_report(both):
    _, b, _ = both
    with pytest.raises(ValueError, match="--report-only"):
        scree.reproduce("drum-60", b, duration=DURATION, set=SETS)
    (b / "report.json").unlink()
    again = scree.reproduce("drum-60", b, duration=DURATION, set=SETS, report_only=True)
    assert again["case"] == "drum-60" and (b / "report.json").is_file()


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="unknown case `drum-61`"):
        scree.reproduce("drum-61", tmp_path / "x")
    with pytest.raises(ValueError, match="jobs 0"):
        scree.reproduce("drum-60", tmp_path / "x", jobs=0)
    with pytest.raises(scree.ScenarioError, match="contact.pp.restitution"):
        scree.reproduce("drum-60", tmp_path / "x", set={"contact.pp.restitution": 2.0}, duration=0.01)
    assert not (tmp_path / "x").exists()
