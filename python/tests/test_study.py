"""Studies through executors: a process pool, and a Monte-Carlo residual
sway study of a shaper over an uncertain length and mass through Dask's
LocalCluster, with nothing of slewsway's own in between."""

import concurrent.futures

import numpy as np
import pytest

import slewsway
from slewsway.study import points


def residual(length, mass, shaper="zvd"):
    """The residual sway (m) the shaper designed at the nominal 0.825 m
    cable leaves on a crane of `length` and `mass`, and the unshaped run's."""
    info = slewsway.info("shaped-stop", length=length, mass=mass, shaper=shaper,
                         shaper_length=0.825)
    return info["residual_sway"], info["residual_sway_unshaped"]


def test_points_are_the_grid_in_order():
    assert points({"a": [1, 2], "b": [3, 4]}) == [
        {"a": 1, "b": 3}, {"a": 1, "b": 4}, {"a": 2, "b": 3}, {"a": 2, "b": 4}]
    assert points([{"a": 1}]) == [{"a": 1}]


def test_a_study_through_a_process_pool_equals_one_in_process():
    grid = {"length": [0.7, 0.825, 0.95], "mass": [1.0]}
    here = slewsway.study(residual, grid)
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        there = slewsway.study(residual, grid, executor=pool)
    assert here == there
    # Designed at 0.825 m: least residual there.
    shaped = [r for r, _ in here]
    assert shaped[1] < shaped[0] and shaped[1] < shaped[2]


def test_a_monte_carlo_residual_sway_study_on_a_dask_local_cluster():
    distributed = pytest.importorskip("distributed")
    rng = np.random.default_rng(2026)
    draws = [{"length": float(l), "mass": float(m)}
             for l, m in zip(rng.normal(0.825, 0.05, 24), rng.uniform(0.5, 2.0, 24))]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            results = slewsway.study(residual, draws, executor=client.get_executor())
    assert results == slewsway.study(residual, draws)
    zvd, unshaped = np.array(results).T
    # ZVD over a 5 % spread of length: most of the unshaped residual gone.
    assert np.median(zvd / unshaped) < 0.1, np.median(zvd / unshaped)
    assert np.all(zvd < unshaped)
