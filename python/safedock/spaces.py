"""Box spaces for the environments: gymnasium.spaces.Box when Gymnasium is importable,
else a small stand-in with the same attributes (low, high, shape, dtype, sample,
contains), so that code written against Gymnasium's API runs without it."""

import numpy as np

try:  # pragma: no cover - gymnasium is optional
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover
    _gymnasium = None

HAVE_GYMNASIUM = _gymnasium is not None


class _Box:
    """A box [low, high] of float64 vectors (gymnasium.spaces.Box's duck type)."""

    def __init__(self, low, high, seed=None):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        if self.low.shape != self.high.shape:
            raise ValueError(f"low has shape {self.low.shape} and high {self.high.shape}; expected equal shapes")
        self.shape = self.low.shape
        self.dtype = np.dtype(np.float64)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Reseeds sample()'s generator."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """A uniform draw from the box (standard normal where a bound is infinite)."""
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        draw = self._rng.standard_normal(self.shape)
        uniform = self._rng.uniform(np.where(bounded, self.low, 0.0), np.where(bounded, self.high, 1.0))
        return np.where(bounded, uniform, draw)

    def contains(self, x):
        """Whether `x` has the box's shape and lies inside it."""
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, float64)"


def make_box(low, high):
    """A Box [low, high] (float64): Gymnasium's if available, else the stand-in."""
    low = np.asarray(low, dtype=np.float64)
    high = np.asarray(high, dtype=np.float64)
    if HAVE_GYMNASIUM:  # pragma: no cover - not installed in this project's CI
        return _gymnasium.spaces.Box(low=low, high=high, dtype=np.float64)
    return _Box(low, high)
