"""What a first run shows while numba compiles (later runs load the machine code from the cache).

* :func:`install` (done by ``import dynamics``) registers a numba compile listener: the first time
  one of the project's functions (``dynamics``, ``rh1_env``, ``agents``, the generated lane
  kernels) is compiled rather than loaded from the cache, one line on stderr says so. Cache hits
  do not compile, so a warm run prints nothing.
* :func:`progress` is the line of the big compile, the substep kernels of :mod:`dynamics.lanes`:
  kernels done out of the total, elapsed and expected seconds, redrawn in place on a terminal (a
  start line and an end line elsewhere).
"""

from __future__ import annotations

import os
import sys
import threading
import time

# While typing, numba builds an error message for every overload it tries and rejects (thousands
# per kernel: each array access tries the templates of ``getitem`` in turn), and with highlighting
# on it wraps each in colorama's stream set-up. Its documented switch, read when numba is first
# imported (``dynamics`` is imported before numba here), turns that off: the messages lose their
# bold face, a first run compiles about a tenth faster (docs/simulator.md). A value set by the
# user is kept.
os.environ.setdefault("NUMBA_DISABLE_ERROR_MESSAGE_HIGHLIGHTING", "1")

PREFIX = "rh1-walk:"
_PACKAGES = ("dynamics", "rh1_env", "agents", "rh1_lanes_")
_state = {"said": False, "quiet": 0}


def _ours(disp) -> bool:
    mod = getattr(getattr(disp, "py_func", None), "__module__", "") or ""
    return mod.startswith(_PACKAGES)


def install() -> None:
    """Register the compile listener once per process (a numba without the event API: nothing)."""
    if _state.get("installed"):
        return
    _state["installed"] = True
    try:
        from numba.core import event
    except ImportError:  # pragma: no cover - numba < 0.53
        return

    class _FirstCompile(event.Listener):
        def on_start(self, ev) -> None:
            if _state["said"] or _state["quiet"] or not _ours(ev.data.get("dispatcher")):
                return
            _state["said"] = True
            print(
                f"{PREFIX} compiling numba functions on first use (first run only; they are cached for later runs)",
                file=sys.stderr,
                flush=True,
            )

        def on_end(self, ev) -> None:
            pass

    event.register("numba:compile", _FirstCompile())


class Progress:
    """``rh1-walk: compiling LABEL (first run only, about N s) [k/total] t s`` on stderr."""

    def __init__(self, label: str, total: int, eta: float, stream=None) -> None:
        self.label, self.total, self.eta = label, int(total), float(eta)
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.done = 0
        self.t0 = time.perf_counter()
        self.t_end: float | None = None  # when the last item was done (the line stops its clock there)
        self._lock = threading.Lock()
        self._threads: list[threading.Thread] = []
        self._stop = threading.Event()
        _state["quiet"] += 1
        _state["said"] = True  # this line says it: no separate first-compile line after it
        self._write(self._line(), end="" if self.tty else "\n")
        if self.tty:
            t = threading.Thread(target=self._redraw, daemon=True)
            t.start()
            self._threads.append(t)

    def _elapsed(self) -> float:
        return (time.perf_counter() if self.t_end is None else self.t_end) - self.t0

    def _line(self) -> str:
        return (
            f"{PREFIX} compiling {self.label} (first run only, about {self.eta:.0f} s) "
            f"[{self.done}/{self.total}] {self._elapsed():.0f} s"
        )

    def _write(self, text: str, end: str = "") -> None:
        try:
            self.stream.write(("\r" if self.tty else "") + text + end)
            self.stream.flush()
        except (OSError, ValueError):  # a closed stream: no progress, the compile goes on
            pass

    def _redraw(self) -> None:
        while not self._stop.wait(0.5):
            with self._lock:
                self._write(self._line())

    def advance(self, n: int = 1) -> None:
        with self._lock:
            self.done = min(self.total, self.done + n)
            if self.done == self.total and self.t_end is None:
                self.t_end = time.perf_counter()

    def watch(self, stream) -> None:
        """Count the lines a worker process writes (one per compiled kernel) in a reader thread."""

        def read() -> None:
            for _ in stream:
                self.advance()

        t = threading.Thread(target=read, daemon=True)
        t.start()
        self._threads.append(t)

    def close(self) -> None:
        if self._stop.is_set():  # abandoned
            return
        self._stop.set()
        for t in self._threads:
            t.join(timeout=1.0)
        _state["quiet"] -= 1
        with self._lock:
            if self.tty:
                self._write(self._line(), end="\n")
            else:
                self._write(f"{PREFIX} compiled {self.label} in {self._elapsed():.0f} s", end="\n")

    def abandon(self) -> None:
        """Stop redrawing without a last line (the work was stopped, not done)."""
        if not self._stop.is_set():
            self._stop.set()
            _state["quiet"] -= 1


def progress(label: str, total: int, eta: float) -> Progress:
    return Progress(label, total, eta)
