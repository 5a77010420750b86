"""A one-line progress bar for terminals (nothing is drawn when stderr is not a terminal)."""
import sys
import time


class ProgressBar:
    def __init__(self, label="", stream=None, width=30, enabled=None):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.width = width
        self.label = label
        self._last = 0.0
        self._drawn = False

    def update(self, fraction, sim_time=None, end_time=None, eta_s=None, status=None,
               force=False):
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.1:
            return
        self._last = now
        fraction = min(max(float(fraction or 0.0), 0.0), 1.0)
        filled = int(round(fraction * self.width))
        text = f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {100 * fraction:5.1f}%"
        if sim_time is not None and end_time:
            text += f"  t={sim_time:.4g}/{end_time:.4g} s"
        if eta_s is not None:
            text += f"  eta {eta_s:.0f} s"
        if status:
            text += f"  {status}"
        self.stream.write(text + "\033[K")
        self.stream.flush()
        self._drawn = True

    def close(self):
        if self.enabled and self._drawn:
            self.stream.write("\n")
            self.stream.flush()
