"""The project's readings of the paper live in docs/readings.md, and every citation points there."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_cited_reading_exists_and_nothing_cites_files_outside_the_repository():
    readings = (ROOT / "docs" / "readings.md").read_text()
    anchors = set(re.findall(r"^## (\S+)$", readings, flags=re.M))
    files = [*ROOT.glob("anguilla/*.py"), *ROOT.glob("notebooks/*.ipynb"), ROOT / "README.md",
             ROOT / "data" / "README.md"]
    cited = set()
    for path in files:
        text = path.read_text()
        assert "NOTES.md" not in text, f"{path.name} cites NOTES.md, which is not in the repository"
        cited |= set(re.findall(r"readings\.md#([a-z0-9-]+)", text))
    assert cited, "no citation of docs/readings.md found"
    assert cited <= anchors, f"cited readings missing from docs/readings.md: {sorted(cited - anchors)}"
