import numpy as np

import mecanum_mrac as mm


def _read_table(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    return header, [line.split(",") for line in lines[1:] if line]


def test_the_table_is_the_command_lines(cli, tmp_path):
    vary = {"controller.k[*]": "lin:40:80:3", "terrain.slope": "list:0.1,0.2"}
    cli("sweep", "-s", "paper-slope", "--set", "sim.duration=2", "--vary", "controller.k[*]=lin:40:80:3",
        "--vary", "terrain.slope=list:0.1,0.2", "-o", tmp_path / "s")
    header, rows = _read_table(tmp_path / "s" / "sweep.csv")
    table = mm.sweep(mm.Scenario.load("paper-slope").set("sim.duration", 2), vary, jobs=2)
    assert list(table) == header
    assert len(table["point"]) == 6
    for i, name in enumerate(header):
        cells = [row[i] for row in rows]
        got = table[name]
        if isinstance(got, list):
            assert got == cells, name
        elif got.dtype == bool:
            assert list(got) == [c == "true" for c in cells], name
        else:
            want = np.array([float(c) if c else np.nan for c in cells])
            assert np.array_equal(got, want, equal_nan=True), name


def test_a_bad_spec_is_a_clear_error():
    import pytest

    with pytest.raises(ValueError, match="--vary controller.k"):
        mm.sweep("paper-slope", {"controller.k[*]": "lin:40"})
    with pytest.raises(ValueError, match="controller.kk"):
        mm.sweep(mm.Scenario.load("paper-slope"), {"controller.kk": "list:1,2"})
