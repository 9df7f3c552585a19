"""anguilla.paper: every number typed in from the paper says where it comes from."""
import json

import pytest

from anguilla.common import published


def test_every_file_of_data_paper_loads_and_cites_its_page():
    files = sorted(p.name for p in published.DATA_DIR.iterdir() if p.suffix in (".json", ".csv"))
    assert len(files) >= 7
    for name in files:
        data = published.load(name)
        if name.endswith(".json"):
            assert data["source"].startswith("McMillen & Holmes (2006)"), name
            assert '"page' in json.dumps(data), name
        else:
            assert data and all(row["page"].strip().isdigit() for row in data), name


def test_missing_and_unsupported_files_are_clear_errors(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError, match="available: .*fig8-prescribed-shapes.json"):
        published.load("fig99.json")
    (tmp_path / "notes.txt").write_text("x")
    monkeypatch.setattr(published, "DATA_DIR", tmp_path)
    with pytest.raises(ValueError, match="unsupported file type '.txt'"):
        published.load("notes.txt")


def test_every_file_of_data_literature_cites_its_sources():
    files = sorted(p.name for p in published.LITERATURE_DIR.glob("*.json"))
    assert files, "data/literature/ is empty"
    for name in files:
        data = published.literature(name)
        for entry in data["values"]:
            assert entry["where"].strip() and entry["use"].split()[0] in ("input", "comparison"), entry["id"]
        assert set(data["by_id"]) == {e["id"] for e in data["values"]}


def test_a_literature_entry_without_its_source_is_refused(tmp_path, monkeypatch):
    good = {"id": "x", "quantity": "q", "value": 1, "units": "1", "use": "input", "where": "p. 1"}
    monkeypatch.setattr(published, "LITERATURE_DIR", tmp_path)
    (tmp_path / "a.json").write_text(json.dumps({"sources": {"s": {"citation": "c", "doi": "d"}},
                                                 "values": [dict(good, source="t")]}))
    with pytest.raises(ValueError, match="unknown source 't'"):
        published.literature("a.json")
    (tmp_path / "b.json").write_text(json.dumps({"sources": {"s": {"citation": "c", "doi": "d"}},
                                                 "values": [{"id": "y", "source": "s"}]}))
    with pytest.raises(ValueError, match="lacks"):
        published.literature("b.json")
    with pytest.raises(FileNotFoundError, match="available: a.json, b.json"):
        published.literature("c.json")
