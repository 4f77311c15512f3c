"""A simulation on a worker thread, watched by the window: samples in a queue, real-time pacing, Pause and Stop.

The observer passed to :func:`nrplanar.study.simulate_objects` runs on the simulating thread after every output
sample. It hands the sample to the window through a queue, sleeps until the wall clock catches up with the
simulated time divided by the playback speed, waits while paused, and returns False once Stop is pressed. A
built-in controller runs without the GIL, so Tk's thread stays responsive meanwhile. None of this touches the
numerics: the result equals that of a run without observer.
"""

from __future__ import annotations

import queue
import threading
import time

from .. import build, schema, study

# Longest single sleep: Pause, Stop and a new speed take effect within this, however slow the playback.
TICK = 0.05


class Runner:
    """One run at a time. The window calls :meth:`start`, :meth:`pause`, :meth:`resume`, :meth:`stop` and
    drains :attr:`samples`: ``("sample", t, q, x, steps, wall, contact)`` items (contact: None, or the pairs'
    points and forces), then one ``("done", result)`` or
    ``("failed", exception, partial_result_or_None)``."""

    def __init__(self):
        self.samples: queue.Queue = queue.Queue()
        self._thread: threading.Thread | None = None
        self._go = threading.Event()  # cleared while paused
        self._stop = threading.Event()
        self._speed = 1.0
        self._anchor = None  # (wall time, simulated time) that pacing counts from

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    @property
    def paused(self) -> bool:
        return self.running and not self._go.is_set()

    @property
    def stopped(self) -> bool:
        """Stop was pressed for the current (or last) run."""
        return self._stop.is_set()

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        if not value > 0:
            raise ValueError(f"speed must be > 0, got {value!r}")
        self._speed = float(value)
        self._anchor = None  # pace from the next sample on at the new speed

    def start(self, run: schema.Run, objects: build.Objects, *, speed: float = 1.0) -> None:
        """Simulate what the form built for `run` on a new thread, paced to `speed` x real time."""
        if self.running:
            raise RuntimeError("a run is in progress; stop it first")
        self.speed = speed
        self._stop.clear()
        self._go.set()
        self.samples = queue.Queue()
        self._thread = threading.Thread(target=self._work, args=(objects, run, self.samples), name="nrplanar-run",
                                        daemon=True)
        self._thread.start()

    def pause(self) -> None:
        self._go.clear()

    def resume(self) -> None:
        self._anchor = None  # the paused time is not made up for
        self._go.set()

    def stop(self) -> None:
        """Stop the run at the next sample (also when paused); the partial result comes through the queue."""
        self._stop.set()
        self._go.set()

    def join(self, timeout: float | None = None) -> None:
        if self._thread is not None:
            self._thread.join(timeout)

    def _observe(self, samples: queue.Queue, t, q, x, steps, contact):
        samples.put(("sample", float(t), q.copy(), x.copy(), int(steps), time.perf_counter(), contact))
        if not self._go.is_set():
            self._go.wait()
            self._anchor = None
        while not self._stop.is_set():
            now = time.perf_counter()
            if self._anchor is None:
                self._anchor = (now, t)
            wait = self._anchor[0] + (t - self._anchor[1]) / self._speed - now
            if wait <= 0:
                break
            self._stop.wait(min(wait, TICK))
        return not self._stop.is_set()

    def _work(self, objects, run, samples):
        try:
            result = study.simulate_objects(objects, run, observer=lambda *sample: self._observe(samples, *sample))
        except Exception as exc:  # shown by the window, with the partial result kept
            samples.put(("failed", exc, getattr(exc, "partial_result", None)))
        else:
            samples.put(("done", result))
