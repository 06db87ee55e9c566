"""A minimal Box space (shape, dtype, low, high) for when gymnasium is not installed."""

import numpy as np


class Box:
    """A box in R^n: every entry of an array of `shape` lies in [low, high] (gymnasium.spaces.Box
    without the dependency; with gymnasium installed the environments expose that class)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self.shape = tuple(int(s) for s in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Reseeds sample()."""
        self._rng = np.random.default_rng(seed)

    def sample(self):
        """A uniform draw (entries with an infinite bound: a unit exponential from the finite
        one, or a standard normal when both are infinite)."""
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape)
        both = np.isfinite(low) & np.isfinite(high)
        out[both] = self._rng.uniform(low[both], high[both])
        lower = np.isfinite(low) & ~np.isfinite(high)
        out[lower] = low[lower] + self._rng.exponential(size=int(lower.sum()))
        upper = ~np.isfinite(low) & np.isfinite(high)
        out[upper] = high[upper] - self._rng.exponential(size=int(upper.sum()))
        none = ~np.isfinite(low) & ~np.isfinite(high)
        out[none] = self._rng.normal(size=int(none.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        """Whether x has this shape and lies inside the bounds."""
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))
