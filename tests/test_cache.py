"""Every cached sweep in data/ still matches the code: one cheap point of each is recomputed."""
import math
from pathlib import Path

import pytest

from anguilla.collection import cache

FILES = sorted(p.stem for p in (Path(cache.DATA_DIR)).glob("*.json"))


@pytest.mark.skipif(not FILES, reason="no cached sweeps in data/ yet")
@pytest.mark.parametrize("name", FILES)
def test_cached_sweep_is_not_stale(name):
    meta, result = cache.load(name)
    assert meta["key"] == cache.cache_key(name, meta["grid"] if "points" not in meta["grid"]
                                          else meta["grid"]["points"], meta["function"])
    fn = cache.resolve_function(meta["function"])
    ok = result.ok
    assert ok, f"{name}: no successful point to check"
    # the cheapest point: the one with the fewest links / shortest run if those exist, else the first
    row = min(ok, key=lambda r: (r.get("n_links", 0), r.get("t_end", 0)))
    params = {k: row[k] for k in result.parameters}
    fresh = fn(**params)
    for key in result.results:
        if isinstance(row.get(key), float) and math.isfinite(row[key]):
            assert fresh[key] == pytest.approx(row[key], rel=1e-6, abs=1e-9), (name, key)


def test_every_sweep_is_listed_in_the_data_readme():
    readme = (Path(cache.DATA_DIR) / "README.md").read_text()
    for name in FILES:
        assert f"`{name}.json`" in readme, f"data/{name}.json is not listed in data/README.md"


def _double(x):
    return {"y": 2.0 * x}


def test_a_missing_data_directory_is_said_and_then_created(tmp_path):
    said = []
    where = tmp_path / "elsewhere" / "data"
    result = cache.cached_sweep("probe", _double, {"x": [0.5]}, directory=where, report=said.append,
                                max_workers=1)
    assert result.ok and "does not exist" in said[0] and "from scratch (1 points)" in said[0]
    assert (where / "probe.json").is_file()
