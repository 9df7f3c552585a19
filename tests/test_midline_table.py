"""anguilla.midline_table: the long-format midline tables (one row per point per frame)."""
import numpy as np
import pytest

from anguilla.common import midline_table, published


def _write(tmp_path, text, name="m.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_table_is_read_into_frames_by_points_in_metres(tmp_path):
    # rows in any order; the unit from the column suffix; NA and empty are missing points
    p = _write(tmp_path, "# a comment\nt,point,x_cm,y_cm,score\n0.02,2,3.0,0.5,1\n0.0,1,1.0,NA,1\n0.0,2,2.0,0.25,1\n"
                         "0.02,1,,0.0,1\n")
    t, x, y, dropped = midline_table.read(p)
    np.testing.assert_array_equal(t, [0.0, 0.02])
    np.testing.assert_allclose(x, [[0.01, 0.02], [np.nan, 0.03]], rtol=1e-15)
    np.testing.assert_allclose(y, [[np.nan, 0.0025], [0.0, 0.005]], rtol=1e-15)
    assert dropped == []


def test_untracked_frames_at_the_ends_are_trimmed_only_when_asked(tmp_path):
    rows = ["t,point,x,y"] + [f"{k * 0.1:.1f},{j},{'' if k in (0, 3) else k + j},{j}" for k in range(4) for j in (1, 2)]
    p = _write(tmp_path, "\n".join(rows) + "\n")
    t, x, y, dropped = midline_table.read(p, units_name="mm")
    assert dropped == [0, 3] and t.size == 2
    np.testing.assert_allclose(x, [[2e-3, 3e-3], [3e-3, 4e-3]], rtol=1e-15)
    t_all, x_all, _, none = midline_table.read(p, units_name="mm", trim=False)
    assert t_all.size == 4 and none == [] and np.all(np.isnan(x_all[[0, 3]]))


def test_the_shipped_trial_reads_as_the_paper_module_gives_it():
    t, x, y, dropped = midline_table.read(published.LITERATURE_DIR / "fishmechr-lamprey-trial.csv")
    trial = published.lamprey_trial()
    assert dropped == [0, 1] and x.shape == (78, 20)
    np.testing.assert_array_equal(t, trial.t)
    np.testing.assert_array_equal(x, trial.x)


@pytest.mark.parametrize("text,units,match", [
    ("t,point,x,y\n0,1,1,1\n", None, r"units = None: give the coordinates' unit"),
    ("t,point,x_mm,y_cm\n0,1,1,1\n", None, r"give different units"),
    ("t,point,x_mm,y_mm\n0,1,1,1\n", "cm", r"units = 'cm' contradicts the columns x_mm, y_mm"),
    ("t,x,y\n0,1,1\n", "m", r"no column for point"),
    ("t,point,x,y\n0,1,1,1\n0,1,2,2\n", "m", r"point 1 appears twice in the frame t = 0 s \(lines 2 and 3\)"),
    ("# note\nt,point,x,y\n0.1,1,1,1\n0.1,2,1,1\n0.1,1,2,2\n", "m", r"point 1 appears twice in the frame t = 0\.1 s \(lines 3 and 5\)"),
    ("t,point,x,y\n0,1,abc,1\n", "m", r"line 2: x = 'abc' is not a number"),
    ("t,point,x,y\n", "m", r"the table has a header but no rows"),
    ("# only a comment\n", "m", r"no table in the file"),
    ("t,point,x,y\n0,1,,\n", "m", r"no point was tracked in any frame"),
])
def test_bad_tables_are_refused_naming_what_is_wrong(tmp_path, text, units, match):
    with pytest.raises(ValueError, match=match):
        midline_table.read(_write(tmp_path, text), units_name=units)


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(ValueError, match=r"no such file"):
        midline_table.read(tmp_path / "absent.csv")


def test_what_spreadsheets_write_is_read(tmp_path):
    # spaces after the separators (", "), a UTF-8 byte-order mark (Excel's "CSV UTF-8"), Windows line ends:
    # the same table as the plain one
    plain = "t,point,x,y\n0.0,1,1.0,0.5\n0.0,2,2.0,0.25\n0.1,1,1.5,0.4\n0.1,2,2.5,0.3\n"
    reference = midline_table.read(_write(tmp_path, plain, "plain.csv"), units_name="cm")
    spaced = _write(tmp_path, plain.replace(",", ", "), "spaced.csv")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(plain.replace("\n", "\r\n").encode("utf-8-sig"))
    for p in (spaced, bom):
        t, x, y, dropped = midline_table.read(p, units_name="cm")
        np.testing.assert_array_equal(t, reference[0])
        np.testing.assert_array_equal(x, reference[1])
        np.testing.assert_array_equal(y, reference[2])


def test_an_implausible_body_length_for_the_unit_is_warned(tmp_path):
    # a 20 cm fish digitised in mm but read as metres is 200 m long: warned, naming the length; in mm, silent
    import warnings

    from anguilla.analysis import kinematics
    rows = ["t,point,x,y"] + [f"{k * 0.02:.2f},{j},{50.0 * j},{2.0 * j}" for k in range(3) for j in range(1, 6)]
    p = _write(tmp_path, "\n".join(rows) + "\n")
    with pytest.warns(kinematics.KinematicsWarning, match=r"the body is 200\.2 m long as read .* check the coordinates' unit"):
        kinematics.read_midline_csv(p, units="m")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        t, x, y, _ = kinematics.read_midline_csv(p, units="mm")
    assert x[0, -1] - x[0, 0] == pytest.approx(0.2)
