"""progress.Progress: the plain-line fallback of sweeps and tunes."""

from __future__ import annotations

import io

from impedance_lab.progress import Progress


def test_plain_lines_come_once_per_tenth_of_the_job():
    """Off a terminal, a job of 100 units finished one by one prints exactly 10 lines, at
    10, 20, …, 100 units done, each from the caller's line function."""
    out = io.StringIO()
    p = Progress(100, 0, True, "cell", out)
    for _ in range(100):
        p.advance(1, lambda q: f"{q.done}/{q.total}")
    assert out.getvalue().split() == [f"{k}/100" for k in range(10, 101, 10)]


def test_a_resumed_job_counts_on_and_disabled_progress_is_silent():
    """A job resumed at 55 of 100 prints its next line at 60 and counts its rate from the
    resume on; with progress disabled nothing is written at all."""
    out = io.StringIO()
    p = Progress(100, 55, True, "trial", out)
    p.advance(4, lambda q: "x")
    assert out.getvalue() == ""
    p.advance(1, lambda q: f"{q.done}")
    assert out.getvalue() == "60\n" and p.rate > 0
    quiet = io.StringIO()
    q = Progress(10, 0, False, "cell", quiet)
    for _ in range(10):
        q.advance(1, lambda r: "never")
    assert quiet.getvalue() == "" and q.done == 10
