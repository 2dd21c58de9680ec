"""Rates with Wilson score intervals."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: z for a two-sided 95% interval.
Z95 = 1.959963984540054


@dataclass(frozen=True)
class Rate:
    """``k`` of ``n`` with its Wilson score interval."""

    k: int
    n: int
    low: float
    high: float

    @property
    def value(self) -> float:
        """The rate k / n (0 when n is 0)."""
        return self.k / self.n if self.n else 0.0


def wilson(k: int, n: int, z: float = Z95) -> Rate:
    """The Wilson score interval of ``k`` successes in ``n`` trials."""
    if n < 0 or not 0 <= k <= n:
        raise ValueError(f"wilson: need 0 <= k <= n, got k = {k}, n = {n}")
    if n == 0:
        return Rate(0, 0, 0.0, 1.0)
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return Rate(k, n, max(0.0, centre - half), min(1.0, centre + half))


#: Two-sided 95% quantiles of Student's t for 1..30 degrees of freedom.
_T95 = (
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
)  # fmt: skip


def t95(df: int) -> float:
    """The 97.5% quantile of Student's t with ``df`` degrees of freedom."""
    if df < 1:
        raise ValueError(f"t95: need at least 1 degree of freedom, got {df}")
    if df <= len(_T95):
        return _T95[df - 1]
    # Cornish-Fisher expansion around the normal quantile to 1/df^3: within 2e-6 beyond 30 df.
    z = Z95
    return (
        z
        + (z**3 + z) / (4 * df)
        + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
        + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3)
    )


@dataclass(frozen=True)
class SeedInterval:
    """The mean of per-seed values with its 95% t-interval (None bounds with one seed)."""

    mean: float
    low: float | None
    high: float | None
    n: int


def t_interval(values: list[float]) -> SeedInterval:
    """Mean and 95% Student-t interval of per-seed values (rates, returns)."""
    n = len(values)
    if n == 0:
        raise ValueError("t_interval: no values")
    mean = sum(values) / n
    if n == 1:
        return SeedInterval(mean, None, None, 1)
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = t95(n - 1) * sd / math.sqrt(n)
    return SeedInterval(mean, mean - half, mean + half, n)


def savgol(y: np.ndarray, window: int, order: int) -> np.ndarray:
    """Savitzky-Golay smoothing: a least-squares polynomial of ``order`` over each window.

    The ends are the polynomial fitted to the first and last full window, evaluated there
    (SciPy's ``mode="interp"``). A series shorter than the window is smoothed with the
    largest odd window it holds.
    """
    y = np.asarray(y, dtype=float)
    n = len(y)
    window = min(window, n if n % 2 else n - 1)
    if window <= order:
        return y.copy()
    if window % 2 == 0:
        raise ValueError(f"savgol: window {window} must be odd")
    half = window // 2
    x = np.arange(-half, half + 1.0)
    vander = np.vander(x, order + 1, increasing=True)
    # Row 0 of the pseudo-inverse gives the fitted value at the window's centre.
    coeffs = np.linalg.pinv(vander)[0]
    out = np.empty(n)
    out[half : n - half] = np.correlate(y, coeffs)  # "valid": only full windows
    head = np.linalg.lstsq(vander, y[:window], rcond=None)[0]
    tail = np.linalg.lstsq(vander, y[n - window :], rcond=None)[0]
    out[:half] = np.vander(x[:half], order + 1, increasing=True) @ head
    out[n - half :] = np.vander(x[half + 1 :], order + 1, increasing=True) @ tail
    return out
