"""The distributions of a dispersion, parsed from the spec and validated.

  normal            mean (default: the parameter's nominal centre), sigma or sigma_fraction
                    (of |centre|), optional truncate (in sigmas, sampled by inverse CDF)
  uniform           low, high
  log_uniform       low, high > 0 (uniform in log)
  uniform_rotation  a random rotation: Haar-uniform without sigma_deg, else a small-angle
                    rotation whose rotation vector is N(0, sigma_deg^2) per axis

Numbers may be scalars or per-axis lists of the parameter's length. Every error names the
spec key (`dispersions.<name>.<field>`).
"""

import math
import numbers

import numpy as np

from .errors import SpecError

FIELDS = {
    'normal': ('dist', 'mean', 'sigma', 'sigma_fraction', 'truncate'),
    'uniform': ('dist', 'low', 'high'),
    'log_uniform': ('dist', 'low', 'high'),
    'uniform_rotation': ('dist', 'sigma_deg'),
}


def is_number(x):
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and math.isfinite(x)


def _fmt(x):
    return '%g' % x if is_number(x) else repr(x)


class Distribution(object):
    """A validated distribution of a parameter whose vector has `size` entries."""

    def __init__(self, key, raw, size):
        self.key = key
        if not isinstance(raw, dict):
            raise SpecError(key, 'must be a map with a `dist` key, got %r' % (raw,))
        self.kind = raw.get('dist')
        if self.kind not in FIELDS:
            raise SpecError(key + '.dist', 'must be one of %s, got %r'
                            % (', '.join(sorted(FIELDS)), self.kind))
        for field in raw:
            if field not in FIELDS[self.kind]:
                raise SpecError('%s.%s' % (key, field), 'unknown key for dist %s (allowed: %s)'
                                % (self.kind, ', '.join(FIELDS[self.kind][1:])))
        self.size = size
        self.mean = self._vector(raw, 'mean')
        self.sigma = self._vector(raw, 'sigma', non_negative=True)
        self.sigma_fraction = self._vector(raw, 'sigma_fraction', non_negative=True)
        self.low = self._vector(raw, 'low')
        self.high = self._vector(raw, 'high')
        self.sigma_deg = self._vector(raw, 'sigma_deg', non_negative=True)
        self.truncate = raw.get('truncate')
        self._check(raw)

    def _vector(self, raw, field, non_negative=False):
        if field not in raw:
            return None
        key = '%s.%s' % (self.key, field)
        value = raw[field]
        items = value if isinstance(value, list) else [value]
        for x in items:
            if not is_number(x):
                raise SpecError(key, 'must be a finite number or a list of %d numbers, got %s'
                                % (self.size, _fmt(x)))
            if non_negative and x < 0:
                raise SpecError(key, 'must be non-negative, got %s' % _fmt(x))
        if isinstance(value, list) and len(value) not in (1, self.size):
            raise SpecError(key, 'must be a number or a list of %d numbers (one per axis), got '
                            '%d' % (self.size, len(value)))
        return np.broadcast_to(np.asarray(items, dtype=float), (self.size,)).copy()

    def _check(self, raw):
        k = self.key
        if self.kind == 'normal':
            if (self.sigma is None) == (self.sigma_fraction is None):
                raise SpecError(k, 'normal needs exactly one of sigma, sigma_fraction')
            if self.truncate is not None and not (is_number(self.truncate) and self.truncate > 0):
                raise SpecError(k + '.truncate', 'must be a positive number of sigmas, got %s'
                                % _fmt(self.truncate))
        elif self.kind in ('uniform', 'log_uniform'):
            for f in ('low', 'high'):
                if f not in raw:
                    raise SpecError(k, '%s needs low and high' % self.kind)
            bad = np.nonzero(~(self.low < self.high))[0]
            if bad.size:
                raise SpecError(k + '.low', 'must be below high, got low %g >= high %g'
                                % (self.low[bad[0]], self.high[bad[0]]))
            if self.kind == 'log_uniform' and not (self.low > 0).all():
                raise SpecError(k + '.low', 'log_uniform needs low > 0, got %g'
                                % self.low.min())

    def centre(self, nominal):
        """The normal's mean: given, else the nominal centre (array of `size`)."""
        return self.mean if self.mean is not None else np.asarray(nominal, dtype=float)

    def sigmas(self, nominal):
        if self.sigma is not None:
            return self.sigma
        return self.sigma_fraction * np.abs(self.centre(nominal))

    def support(self, nominal):
        """(lowest, highest) values it can give, per entry (inf without truncation)."""
        if self.kind == 'normal':
            t = self.truncate if self.truncate is not None else np.inf
            c, s = self.centre(nominal), self.sigmas(nominal)
            with np.errstate(invalid='ignore'):
                lo = np.where(s > 0, c - t * s, c)
                hi = np.where(s > 0, c + t * s, c)
            return lo, hi
        if self.kind in ('uniform', 'log_uniform'):
            return self.low, self.high
        return None, None

    def draw(self, rng, nominal):
        """One sample of `size` values (not for uniform_rotation)."""
        if self.kind == 'normal':
            if self.truncate is None:
                z = rng.standard_normal(self.size)
            else:
                from scipy import special  # inverse normal CDF
                a = special.ndtr(-self.truncate)
                z = special.ndtri(a + (1.0 - 2.0 * a) * rng.random(self.size))
            return self.centre(nominal) + self.sigmas(nominal) * z
        u = rng.random(self.size)
        if self.kind == 'uniform':
            return self.low + (self.high - self.low) * u
        if self.kind == 'log_uniform':
            return np.exp(np.log(self.low) + (np.log(self.high) - np.log(self.low)) * u)
        raise ValueError('draw: %s is a rotation distribution' % self.kind)

    def describe(self):
        """A short human-readable form for the report."""
        def v(a):
            if a is None:
                return ''
            return '%g' % a[0] if np.all(a == a[0]) else '[%s]' % ', '.join('%g' % x for x in a)
        if self.kind == 'normal':
            s = ('sigma %s' % v(self.sigma) if self.sigma is not None
                 else 'sigma %s x |mean|' % v(self.sigma_fraction))
            m = 'mean %s, ' % v(self.mean) if self.mean is not None else 'nominal +- '
            t = ', truncated at %g sigma' % self.truncate if self.truncate is not None else ''
            return 'normal, %s%s%s' % (m, s, t)
        if self.kind in ('uniform', 'log_uniform'):
            return '%s [%s, %s]' % (self.kind, v(self.low), v(self.high))
        if self.sigma_deg is None:
            return 'uniform random rotation'
        return 'small rotation, sigma %s deg per axis' % v(self.sigma_deg)
