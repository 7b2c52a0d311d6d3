"""SIGTERM as an exception (so cleanup runs and the last good report stays), and a window where it
cannot land (the two renames of a report swap)."""
from contextlib import contextmanager
import signal


class Terminated(BaseException):
    """SIGTERM arrived. A BaseException so that per-point error capture does not swallow it."""


def _raise(signum, frame):
    raise Terminated(f"signal {signum}")


@contextmanager
def sigterm_raises():
    old = signal.signal(signal.SIGTERM, _raise)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


@contextmanager
def uninterrupted():
    sigs = {signal.SIGTERM, signal.SIGINT}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)
