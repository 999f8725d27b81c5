"""The attributes of `ScenarioError` come from the library's typed errors:
the key, the value as a Python object, and the file, line and column (or the
override) of each problem."""

import pytest
import scree

from conftest import LEDGE


def raised(path, **kw):
    with pytest.raises(scree.ScenarioError) as ei:
        scree.Scenario.load(path, **kw)
    return ei.value


def where(text, needle):
    """1-based line and column of the first `needle` in `text`."""
    at = text.index(needle)
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


def test_an_unknown_key_in_a_file_is_located_at_the_key(tmp_path):
    text = LEDGE.read_text().replace("dt = 1.0e-6", "dt = 1.0e-6\ndurration = 0.5", 1)
    p = tmp_path / "typo.toml"
    p.write_text(text)
    e = raised(p)
    line, column = where(text, "durration")
    assert (e.key, e.value) == ("run.durration", 0.5)
    assert (e.file, e.line, e.column) == (str(p), line, column)
    assert e.location == f"{p}:{line}:{column}"
    assert e.job is None
    assert "did you mean `duration`" in e.message
    assert e.errors[0]["line"] == line and e.errors[0]["value"] == 0.5


def test_a_list_value_comes_through_typed():
    e = raised(LEDGE, set={"run.gravity": [0.0, -9.81]})
    assert e.key == "run.gravity"
    assert e.value == [0.0, -9.81] and isinstance(e.value, list)
    assert e.location == "--set run.gravity=[0.0, -9.81]"
    assert (e.file, e.line, e.column) == (None, None, None)


def test_a_problem_found_when_placing_has_its_position_and_value(tmp_path):
    # dt far above the critical time is refused by check(), after loading
    text = LEDGE.read_text().replace("dt = 1.0e-6", "dt = 1.0e-3", 1)
    assert text != LEDGE.read_text()
    p = tmp_path / "big-dt.toml"
    p.write_text(text)
    s = scree.Scenario.load(p)
    with pytest.raises(scree.ScenarioError) as ei:
        s.check()
    e = ei.value
    line, column = where(text, "1.0e-3")
    assert (e.key, e.value) == ("run.dt", 1.0e-3)
    assert (e.file, e.line, e.column) == (str(p), line, column)


def test_an_override_is_the_location_of_what_it_set():
    e = raised(LEDGE, set={"run.duration": 0.01, "contact.pp.mu_s": -1})
    assert (e.key, e.value) == ("contact.pp.mu_s", -1)
    assert e.location == "--set contact.pp.mu_s=-1"
    assert (e.file, e.line, e.column, e.job) == (None, None, None, None)


def test_an_unreadable_file_names_it_without_a_position(tmp_path):
    p = tmp_path / "absent.toml"
    e = raised(p)
    assert (e.key, e.value) == (None, None)
    assert (e.file, e.line, e.column) == (str(p), None, None)
    assert e.location == str(p)
