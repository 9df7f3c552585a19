"""anguilla.sweep and anguilla.cache: grids, failures, executors, progress, cache states."""
import concurrent.futures
import json
import math

import pytest

from anguilla import cache, sweep


def point(x, y=1.0):
    if x < 0:
        raise ValueError(f"x = {x} must be >= 0")
    return {"root": math.sqrt(x) * y, "double": 2 * x}


def test_grid_is_a_cartesian_product_or_a_list():
    pts = sweep.grid_points({"x": [1, 2], "y": [10, 20, 30]})
    assert len(pts) == 6 and pts[0] == {"x": 1, "y": 10} and pts[-1] == {"x": 2, "y": 30}
    assert sweep.grid_points([{"x": 1}, {"x": 4, "y": 2}]) == [{"x": 1}, {"x": 4, "y": 2}]
    assert sweep.grid_points({"x": 3}) == [{"x": 3}]
    with pytest.raises(ValueError, match=r"grid\['x'\] is empty"):
        sweep.grid_points({"x": []})
    with pytest.raises(ValueError, match="must be a dict"):
        sweep.grid_points(5)


def test_failed_points_are_recorded_and_the_rest_kept():
    res = sweep.sweep(point, {"x": [4.0, -1.0, 9.0]}, max_workers=2, units={"root": "m"})
    assert [r["root"] for r in res.ok] == [2.0, 3.0]
    assert res.failed[0]["error"] == "ValueError: x = -1.0 must be >= 0"
    assert res.summary() == "2 of 3 points succeeded; 1 failed: ValueError: x = -1.0 must be >= 0"
    col = res.column("root")
    assert col[0] == 2.0 and math.isnan(col[1])
    assert res.units == {"root": "m"} and res.metadata["function"].endswith(":point")
    assert res.where(x=9.0).rows[0]["double"] == 18.0


def test_any_executor_works_thread_pool_and_process_pool():
    grid = {"x": [1.0, 4.0], "y": [1.0, 2.0]}
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        a = sweep.sweep(point, grid, ex)
    with concurrent.futures.ProcessPoolExecutor(2) as ex:
        b = sweep.sweep(point, grid, ex)
    assert a.rows == b.rows and a.column("root").tolist() == [1.0, 2.0, 2.0, 4.0]


def test_dask_distributed_client_executor_works_unchanged():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        res = sweep.sweep(point, {"x": [1.0, 4.0, -2.0]}, client.get_executor())
    assert res.column("root")[:2].tolist() == [1.0, 2.0] and len(res.failed) == 1


def test_progress_bar_is_silent_when_not_a_terminal(capfd):
    sweep.sweep(point, {"x": [1.0, 2.0]}, max_workers=1)
    captured = capfd.readouterr()
    assert captured.err == "" and captured.out == ""


def test_cache_hit_miss_mismatch_and_corruption(tmp_path):
    said = []
    grid = {"x": [1.0, 4.0]}
    a = cache.cached_sweep("demo", point, grid, directory=tmp_path, report=said.append, rebuild="cmd")
    assert "wrote" in said[-1]
    doc = json.loads((tmp_path / "demo.json").read_text())
    assert doc["grid"] == grid and doc["function"].endswith(":point") and doc["rebuild"] == "cmd"
    b = cache.cached_sweep("demo", point, grid, directory=tmp_path, report=said.append)
    assert "loaded" in said[-1] and b.rows == a.rows  # hit
    cache.cached_sweep("demo", point, {"x": [1.0, 9.0]}, directory=tmp_path, report=said.append)
    assert "does not match (parameters or function changed)" in said[-2]  # miss: other grid
    cache.cached_sweep("demo", point, {"x": [1.0, 9.0]}, directory=tmp_path, report=said.append,
                       recompute=True)
    assert "recompute=True" in said[-2]
    # corrupt the rows: detected by their hash, reported, and recomputed, never used
    doc = json.loads((tmp_path / "demo.json").read_text())
    doc["table"]["rows"][0]["root"] = 123.0
    (tmp_path / "demo.json").write_text(json.dumps(doc))
    with pytest.raises(cache.CacheError, match="rows do not match their hash"):
        cache.load("demo", tmp_path)
    c = cache.cached_sweep("demo", point, {"x": [1.0, 9.0]}, directory=tmp_path, report=said.append)
    assert "corrupted" in said[-2] and c.rows[0]["root"] == 1.0
    (tmp_path / "demo.json").write_text("{not json")
    with pytest.raises(cache.CacheError, match="not valid JSON"):
        cache.load("demo", tmp_path)
