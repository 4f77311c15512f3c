"""Runs and studies: one checked run simulated (:func:`simulate_run`), many in parallel (:func:`simulate_many`)
on a thread pool or any ``concurrent.futures.Executor`` (a process pool, Dask's or Ray's).
"""

from __future__ import annotations

import concurrent.futures
import os
import threading

from . import build
from .schema import Run
from .simulation import progress_bar, simulate


def simulate_run(run: Run, observer=None, progress=None, cancel=None):
    """Build the arm, task and controller of a checked run and simulate it; returns a Result whose metadata holds
    the run. Without t_end the run lasts as long as the task's motion; a kinematic controller integrates q only.
    `observer` and `progress` are passed on to :func:`nrplanar.simulate` (live displays, Pause and Stop; a bar)."""
    objects = build.objects(run)
    return simulate_objects(objects, run, observer=observer, progress=progress, cancel=cancel)


def simulate_objects(objects: build.Objects, run: Run | None = None, observer=None, progress=None, cancel=None):
    """Simulate what :func:`nrplanar.build.objects` built (the window builds once, then runs this)."""
    try:
        result = simulate(objects.model, objects.controller, objects.task, None, objects.q0, objects.qd0,
                          options=objects.options, limits=objects.limits, obstacles=objects.obstacles or None,
                          collision=objects.collision, contact=objects.contact, force_sensor=objects.force_sensor,
                          observer=observer,
                          progress=progress,
                          kinematic=objects.kinematic, cancel=cancel)
    except BaseException as exc:
        partial = getattr(exc, "partial_result", None)
        if run is not None and partial is not None and hasattr(partial, "meta"):
            partial.meta["run"] = run.as_dict()
        raise
    if run is not None:
        result.meta["run"] = run.as_dict()
    return result


def run_one(run, cancel=None):
    """Simulate one study item: a :class:`nrplanar.schema.Run` or a dict of :func:`nrplanar.simulate` arguments.

    A module-level function, so that process pools and cluster executors can send it to their workers; `cancel`
    (a threading.Event, for the thread pool) stops it early."""
    if isinstance(run, Run):
        return simulate_run(run, progress=False, cancel=cancel)
    return simulate(**{"progress": False, **run, **({"cancel": cancel} if cancel is not None else {})})


def simulate_many(runs, *, workers: int | None = None, executor: concurrent.futures.Executor | None = None,
                  progress: bool | None = None, return_exceptions: bool = False) -> list:
    """Simulate many runs in parallel and return their Results in the order given.

    runs        an iterable of dicts of :func:`nrplanar.simulate` arguments, or of checked runs (these are plain
                data, so they also travel to process pools and cluster executors)
    workers     threads of the default pool (default: the number of CPUs); built-in controllers release the GIL,
                so threads run in parallel
    executor    any ``concurrent.futures.Executor`` to use instead (ProcessPoolExecutor, Dask's
                ``client.get_executor()``, ...); it is not shut down here
    progress    a tqdm progress bar; default: on when stderr is a terminal
    return_exceptions  put a failed run's exception in its place instead of raising the first one

    Ctrl-C (or the first failure, without return_exceptions) stops the runs of the default pool within
    milliseconds: they share a cancel event that every run polls.
    """
    runs = list(runs)
    own = executor is None
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=workers or os.cpu_count()) if own else executor
    cancel = threading.Event() if own else None  # a thread pool's runs can see it; another process's cannot
    bar = progress_bar(progress, total=len(runs), unit="run")
    try:
        futures = [pool.submit(run_one, r, cancel) if own else pool.submit(run_one, r) for r in runs]
        index = {f: i for i, f in enumerate(futures)}
        results: list = [None] * len(runs)
        for f in concurrent.futures.as_completed(futures):
            i = index[f]
            try:
                results[i] = f.result()
            except Exception as exc:
                if not return_exceptions:
                    for other in futures:
                        other.cancel()
                    raise
                results[i] = exc
            if bar is not None:
                bar.update()
        return results
    except BaseException:
        if cancel is not None:
            cancel.set()
        raise
    finally:
        if bar is not None:
            bar.close()
        if own:
            pool.shutdown(wait=True, cancel_futures=True)
