"""Progress of a long job (sweep cells, tune trials): a live tqdm bar on a terminal, else a
plain line every 10 % (for logs and CI)."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

__all__ = ["Progress"]


class Progress:
    """Counts finished units of a job of ``total`` units, ``done`` of them finished before.

    Args:
        total: Units in the whole job [-].
        done: Units already finished when this starts (a resumed job) [-].
        enabled: Show anything at all.
        unit: The tqdm unit name ("cell", "trial").
        out: Where to write (a tqdm bar only if it is a terminal).
        postfix: The bar's first postfix (e.g. ``diverged=0``).
    """

    def __init__(
        self, total: int, done: int, enabled: bool, unit: str, out=sys.stderr, **postfix: Any
    ):
        self.total, self.done, self.start = total, done, done
        self.enabled, self.out = enabled, out
        self.t0 = time.monotonic()
        self.next_tenth = (10 * done // max(total, 1) + 1) if total else 11
        self.bar = None
        if enabled and getattr(out, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=done, unit=unit, file=out, dynamic_ncols=True)
            if postfix:
                self.bar.set_postfix(**postfix)

    @property
    def rate(self) -> float:
        """Units finished per second since this started [1/s]."""
        return (self.done - self.start) / max(time.monotonic() - self.t0, 1e-9)

    def advance(self, n: int, line: Callable[[Progress], str], **postfix: Any) -> None:
        """``n`` more units finished: update the bar (with ``postfix``), or print ``line(self)``
        when another tenth of the job is done."""
        self.done += n
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.update(n)
            self.bar.set_postfix(**postfix)
            return
        if self.total and self.done * 10 >= self.next_tenth * self.total:
            print(line(self), file=self.out, flush=True)
            self.next_tenth = 10 * self.done // self.total + 1

    def close(self) -> None:
        """End the bar (a no-op for plain lines)."""
        if self.bar is not None:
            self.bar.close()
