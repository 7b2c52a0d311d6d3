"""Progress without a dependency: a bar per study (and the overall count) on a terminal, and one clean
line per finished study otherwise (nightly logs)."""
import sys
import time

WIDTH = 30


class Progress:
    def __init__(self, n_studies: int, stream=None, log=None, tty=None):
        self.stream = stream or sys.stderr
        self.log = log or sys.stdout
        self.tty = self.stream.isatty() if tty is None else tty
        self.n_studies = n_studies
        self.finished = 0

    def points(self, name: str):
        """Callback ``(done, total)`` for one study's points: redraws the bar on a terminal."""
        start = time.time()

        def update(done, total):
            if not self.tty:
                return
            filled = int(WIDTH * done / max(total, 1))
            bar = "#" * filled + "." * (WIDTH - filled)
            self.stream.write(f"\r[{self.finished + 1}/{self.n_studies}] {name:24s} [{bar}] "
                              f"{done}/{total} points {time.time() - start:6.1f} s")
            self.stream.flush()
        return update

    def done(self, name: str, points: int, failed: int, wall_s: float, cached: bool, where: str = ""):
        self.finished += 1
        if self.tty:
            self.stream.write("\r\033[K")
            self.stream.flush()
        how = "from cache" if cached else "simulated"
        tail = f" -> {where}" if where else ""
        self.log.write(f"[{self.finished}/{self.n_studies}] {name}: {points} points, {failed} failed, "
                       f"{wall_s:.1f} s ({how}){tail}\n")
        self.log.flush()
