"""Studies beyond one machine: a function over a grid, through any executor."""

from concurrent.futures import Executor
from itertools import product
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Union

Grid = Union[Mapping[str, Iterable[Any]], Iterable[Mapping[str, Any]]]


def points(grid: Grid) -> List[Dict[str, Any]]:
    """The points of ``grid``: a mapping of names to values is its Cartesian
    product (in order, the last name varying fastest); a sequence of mappings
    is taken as it is."""
    if isinstance(grid, Mapping):
        names = list(grid)
        return [dict(zip(names, values)) for values in product(*(list(grid[n]) for n in names))]
    return [dict(p) for p in grid]


def _call(function: Callable[..., Any], point: Dict[str, Any]) -> Any:
    return function(**point)


def study(
    function: Callable[..., Any],
    grid: Grid,
    executor: Optional[Executor] = None,
) -> List[Any]:
    """``function(**point)`` for every point of ``grid``, in the grid's order.

    ``executor`` is any :class:`concurrent.futures.Executor`: a
    ``ProcessPoolExecutor`` on one machine, ``distributed.Client(...).get_executor()``
    (Dask) or Ray's, for a cluster; None runs in this process. The function and
    the points must be picklable for an executor in other processes (a
    module-level function, plain values): nothing of slewsway's own is in
    between, each worker imports slewsway itself.
    """
    pts = points(grid)
    if executor is None:
        return [function(**p) for p in pts]
    futures = [executor.submit(_call, function, p) for p in pts]
    return [f.result() for f in futures]
