"""argparse types shared by the rig scripts (``rigs/*.py``): bad values are usage errors (exit 2)."""
import argparse
import math


def positive_number(text) -> float:
    """A finite number > 0 (speeds, amplitudes)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return v
