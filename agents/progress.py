"""Progress bars for the ``rh1`` commands: tqdm behind the ``progress(done, total)`` callables that the
controllers, recorders and evaluations call."""

from __future__ import annotations

from tqdm import tqdm


class Progress:
    """``progress(done, total)`` drawn as a tqdm bar on stderr (``label`` in front, closed at the end)."""

    def __init__(self, label: str, unit: str = "step") -> None:
        self.label, self.unit = label, unit
        self.bar: tqdm | None = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None:
            self.bar = tqdm(total=total, desc=self.label, unit=self.unit, dynamic_ncols=True, mininterval=0.1)
        self.bar.update(done - self.bar.n)
        if done >= total:
            self.bar.close()


__all__ = ["Progress"]
