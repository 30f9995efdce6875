"""The simulation benchmark reports what it claims (no timing assertions)."""

from itl.benchmarking.scene import bench_scenes


def test_bench_scenes_fields():
    res = bench_scenes(n_scenes=2, n_objects=4, seed=5)
    assert res["dim"] == 68 and res["scenes"] == 2 and res["objects"] == 4
    assert 0 < res["median_s"] <= res["p90_s"] <= res["max_s"]
