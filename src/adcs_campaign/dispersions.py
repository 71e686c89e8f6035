"""The dispersed parameters and one run's inputs drawn from them.

Each parameter of the spec's `dispersions:` names a quantity with its unit in the name and
maps to configuration keys. Everything physical goes under `plant:` of the run's overrides
file (the truth is dispersed, the flight software keeps the nominal value); the epoch is a
scenario value and is set for both sides.

Reproducibility: a run's values depend only on the campaign seed, the run id and the
parameter's name: parameter P of run i draws from numpy's
`SeedSequence(seed, spawn_key=(i, 1, crc32(P)))`, and the run's adcs_sim seed comes from
`SeedSequence(seed, spawn_key=(i, 0))`. No worker state, run order or other parameter
enters, so any engine gives the same inputs, and adding a dispersion leaves the others'
values unchanged.

Kinds of parameter:
  value     the configured value itself (normal's mean defaults to the nominal value)
  offset    added to the nominal value (mean defaults to 0)
  scale     multiplies the nominal value (mean defaults to 1)
  rotation  a rotation R applied to the nominal matrix: A' = R A (uniform_rotation)
The inertia is dispersed as principal moments p (in the nominal's ascending order) and a
small rotation R of the principal axes: I' = R V diag(p) V^T R^T, redrawn while the moments
violate the triangle inequality.
"""

import datetime
import zlib
from collections import OrderedDict

import numpy as np

from . import rotations
from .distributions import Distribution
from .errors import SpecError

INF = float('inf')
EPOCH_FORMAT = '%Y-%m-%dT%H:%M:%S'
REDRAWS = 1000


class Param(object):
    """kind: value | offset | scale | rotation; key: the config key ({unit}: each jet or
    surface); length: entries of its vectors in the spec (a number, or 'jets' / 'surfaces'
    for one per unit); units: 'jets' / 'surfaces' when it applies to each of them; domain
    (lo, hi) of the resulting value, lo excluded when lo_open; full_rotation: a uniformly
    random rotation is allowed; both_sides: a scenario value for truth and flight software."""

    def __init__(self, kind, key, length=1, units=None, domain=(-INF, INF), lo_open=False,
                 full_rotation=False, both_sides=False):
        self.kind, self.key, self.length, self.units = kind, key, length, units
        self.domain, self.lo_open, self.full_rotation = domain, lo_open, full_rotation
        self.both_sides = both_sides

    def allowed(self):
        if self.kind == 'rotation':
            return ('uniform_rotation',)
        return ('normal', 'uniform', 'log_uniform')


POSITIVE = dict(domain=(0.0, INF), lo_open=True)
PARAMETERS = OrderedDict([
    ('initial_rate_deg_s', Param('value', 'mission/initial_rate_deg_s', 3)),
    ('initial_attitude', Param('rotation', 'mission/initial_attitude_A_BN', full_rotation=True)),
    ('initial_wheel_momentum_nms', Param('value', 'mission/initial_wheel_momentum_nms', 4)),
    ('inertia_principal_kgm2', Param('value', 'spacecraft/inertia_kgm2', 3, **POSITIVE)),
    ('inertia_rotation_deg', Param('rotation', 'spacecraft/inertia_kgm2')),
    ('com_m', Param('value', 'spacecraft/com_m', 3)),
    ('residual_dipole_am2', Param('value', 'spacecraft/residual_dipole_am2', 3)),
    ('drag_coefficient', Param('value', 'spacecraft/drag_coefficient', **POSITIVE)),
    ('srp_rho_d', Param('value', 'spacecraft/surfaces/{unit}/rho_d', 'surfaces', 'surfaces',
                        domain=(0.0, 1.0))),
    ('srp_rho_s', Param('value', 'spacecraft/surfaces/{unit}/rho_s', 'surfaces', 'surfaces',
                        domain=(0.0, 1.0))),
    ('density_scale', Param('value', 'environment/atmosphere/density_scale', **POSITIVE)),
    ('gyro_arw_deg_sqrt_h', Param('value', 'sensors/gyro/arw_deg_sqrt_h', domain=(0.0, INF))),
    ('gyro_rrw_deg_h_sqrt_h', Param('value', 'sensors/gyro/rrw_deg_h_sqrt_h',
                                    domain=(0.0, INF))),
    ('gyro_initial_bias_deg_h', Param('value', 'sensors/gyro/initial_bias_deg_h', 3)),
    ('star_tracker_accuracy_deg', Param('value', 'sensors/star_tracker/accuracy_deg',
                                        **POSITIVE)),
    ('star_tracker_misalignment_deg', Param('rotation', 'sensors/star_tracker/a_b_s')),
    ('jet_thrust_scale', Param('scale', 'actuators/jets/thrust_n', **POSITIVE)),
    ('jet_misalignment_deg', Param('offset', 'actuators/jets/{unit}/inclination_deg', 'jets',
                                   'jets')),
    ('jet_position_m', Param('offset', 'actuators/jets/{unit}/position_m', 3, 'jets')),
    ('wheel_max_torque_nm', Param('value', 'actuators/wheels/max_torque_nm', **POSITIVE)),
    ('wheel_max_momentum_nms', Param('value', 'actuators/wheels/max_momentum_nms',
                                     **POSITIVE)),
    ('epoch_window_s', Param('offset', 'mission/epoch_utc', both_sides=True)),
])
UNIT_PARENTS = {'jets': 'actuators/jets', 'surfaces': 'spacecraft/surfaces'}


def suffixes(n):
    """Column suffixes of an n-vector: _x/_y/_z, _11.._33 for 3x3, else _1.._n."""
    if n == 1:
        return ['']
    if n == 3:
        return ['_x', '_y', '_z']
    if n == 9:
        return ['_%d%d' % (i, j) for i in (1, 2, 3) for j in (1, 2, 3)]
    return ['_%d' % (i + 1) for i in range(n)]


class Dispersion(object):
    """A spec entry bound to its parameter and the base configuration's nominal values.
    units: the jets or surfaces it applies to ([None] for a plain key); spec_len: the
    length of its per-axis vectors in the spec."""

    def __init__(self, name, raw, base):
        self.name, self.param = name, PARAMETERS[name]
        self.key = 'dispersions.' + name
        p = self.param
        self.units = base.names(UNIT_PARENTS[p.units]) if p.units else [None]
        self.spec_len = len(self.units) if p.length == p.units else p.length
        if isinstance(raw, dict) and 'dist' in raw and raw['dist'] not in p.allowed():
            raise SpecError(self.key + '.dist', 'must be %s for %s, got %r'
                            % (' or '.join(p.allowed()), name, raw['dist']))
        self.dist = Distribution(self.key, raw, 3 if p.kind == 'rotation' else self.spec_len)
        self.nominal = self._nominal(base)
        if p.kind == 'rotation':
            self._check_rotation()
        else:
            self._check_values()

    # -- nominal values and validation --
    def config_keys(self):
        return [self.param.key.replace('{unit}', u) if u else self.param.key for u in self.units]

    def _nominal(self, base):
        """The normal's default centre: the nominal value, 0 (offset), 1 (scale)."""
        p = self.param
        for k in self.config_keys():
            if k not in base.plant:
                raise SpecError(self.key, 'the base configuration has no key %s' % k)
        if p.kind == 'offset':
            return np.zeros(self.spec_len)
        if p.kind == 'scale':
            return np.ones(self.spec_len)
        if self.name == 'inertia_principal_kgm2':
            return principal_axes(base.plant[p.key])[0]
        if p.kind == 'value':
            vals = [base.plant[k] for k in self.config_keys()]
            return np.atleast_1d(np.asarray(vals if p.units else vals[0], dtype=float))
        return None

    def _check_rotation(self):
        if self.dist.sigma_deg is None and not self.param.full_rotation:
            raise SpecError(self.key + '.sigma_deg', 'a misalignment needs sigma_deg (a small '
                            'rotation), not a uniformly random rotation')

    def _check_values(self):
        d, p = self.dist, self.param
        if d.kind == 'normal' and d.sigma_fraction is not None and p.kind == 'offset':
            raise SpecError(self.key + '.sigma_fraction', 'an offset has centre 0; give sigma')
        if self.name == 'inertia_principal_kgm2':
            check_principal(self.key + ('.mean' if d.kind == 'normal' else '.low'),
                            d.centre(self.nominal) if d.kind == 'normal'
                            else (d.low + d.high) / 2.0)
        if p.kind != 'offset':
            self._check_domain()

    def _inside(self, x):
        lo, hi = self.param.domain
        return (x > lo if self.param.lo_open else x >= lo) and x <= hi

    def _check_domain(self):
        d = self.dist
        if d.kind == 'normal':
            for c in d.centre(self.nominal):
                if not self._inside(c):
                    raise SpecError(self.key + '.mean', 'must be in %s, got %g'
                                    % (self._domain_text(), c))
        lo, hi = d.support(self.nominal)
        for x, field in [(x, 'low') for x in lo] + [(x, 'high') for x in hi]:
            if not self._inside(x):
                if d.kind == 'normal':
                    raise SpecError(self.key + '.truncate', 'the distribution reaches %g, '
                                    'outside %s; truncate it (in sigmas) or narrow it'
                                    % (x, self._domain_text()))
                raise SpecError('%s.%s' % (self.key, field), 'must be in %s, got %g'
                                % (self._domain_text(), x))

    def _domain_text(self):
        lo, hi = self.param.domain
        return '%s%g, %g%s' % ('(' if self.param.lo_open else '[', lo, hi,
                               ')' if hi == INF else ']')

    # -- sampling --
    def columns(self):
        """The in_* column names of this dispersion, in order."""
        stem, p = 'in_' + self.name, self.param
        if p.kind == 'rotation':
            return [stem + s for s in suffixes(3)]
        if p.units and p.length == p.units:  # one value per jet or surface
            return ['%s_%s' % (stem, u) for u in self.units]
        if p.units:  # a vector per jet
            return ['%s_%s%s' % (stem, u, s) for u in self.units for s in suffixes(p.length)]
        return [stem + s for s in suffixes(self.spec_len)]

    def draw(self, rng):
        """A rotation matrix (rotation kinds), else the drawn values (one row per unit when
        a per-axis vector applies to every jet)."""
        d = self.dist
        if self.param.kind == 'rotation':
            if d.sigma_deg is None:
                return rotations.uniform_rotation(rng)
            return rotations.from_rotvec(np.radians(d.sigma_deg) * rng.standard_normal(3))
        if self.param.units and self.param.length != self.param.units:
            return np.array([d.draw(rng, self.nominal) for _ in self.units])
        return d.draw(rng, self.nominal)


def principal_axes(inertia9):
    """(ascending principal moments, eigenvectors as columns) of a row-major inertia."""
    I = np.asarray(inertia9, dtype=float).reshape(3, 3)
    w, V = np.linalg.eigh((I + I.T) / 2.0)
    if np.linalg.det(V) < 0:
        V[:, 2] = -V[:, 2]
    return w, V


def principal_ok(p):
    s = np.sort(np.asarray(p, dtype=float))
    return bool(s[0] > 0 and s[0] + s[1] >= s[2] * (1.0 + 1e-9))


def check_principal(key, p):
    s = np.sort(np.asarray(p, dtype=float))
    if not s[0] > 0:
        raise SpecError(key, 'principal moments %s are not positive definite'
                        % list(np.round(p, 9)))
    if not principal_ok(p):
        raise SpecError(key, 'principal moments %s violate the triangle inequality '
                        '(%g + %g < %g): no physical body has them'
                        % (list(np.round(p, 9)), s[0], s[1], s[2]))


def stream(master_seed, run_id, name):
    ss = np.random.SeedSequence(master_seed, spawn_key=(run_id, 1, zlib.crc32(name.encode())))
    return np.random.default_rng(ss)


def run_seed(master_seed, run_id):
    """The run's adcs_sim seed in [0, 2^31 - 1]."""
    ss = np.random.SeedSequence(master_seed, spawn_key=(run_id, 0))
    return int(ss.generate_state(1, dtype=np.uint32)[0] & 0x7fffffff)


class RunInputs(object):
    """run_id, seed, inputs (in_* column -> value), plant and both (config key -> value)."""

    def __init__(self, run_id, seed):
        self.run_id, self.seed = run_id, seed
        self.inputs = OrderedDict()
        self.plant = OrderedDict()
        self.both = OrderedDict()

    def overrides_document(self):
        """The overrides file's content: plant-only leaves under plant:, the rest top level."""
        doc = {}
        if self.plant:
            doc['plant'] = nest(self.plant)
        doc.update(nest(self.both))
        return doc


def nest(flat):
    out = {}
    for key, value in flat.items():
        node = out
        parts = key.split('/')
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return out


def _floats(a):
    return [float(x) for x in np.ravel(a)]


def sample_run(dispersions, base, master_seed, run_id):
    """The inputs of run `run_id` (a pure function of its arguments)."""
    run = RunInputs(run_id, run_seed(master_seed, run_id))
    drawn = {}
    for name, disp in dispersions.items():
        rng = stream(master_seed, run_id, name)
        value = disp.draw(rng)
        if name == 'inertia_principal_kgm2':
            for _ in range(REDRAWS):
                if principal_ok(value):
                    break
                value = disp.draw(rng)
            else:
                raise SpecError('dispersions.' + name, 'no physical inertia in %d draws'
                                % REDRAWS)
        if name == 'srp_rho_s':
            rho_d = drawn.get('srp_rho_d', _nominal_rho_d(base, disp.units))
            for _ in range(REDRAWS):
                if np.all(value + rho_d <= 1.0):
                    break
                value = disp.draw(rng)
            else:
                raise SpecError('dispersions.' + name, 'rho_s + rho_d > 1 in %d draws'
                                % REDRAWS)
        drawn[name] = value
        if disp.param.kind == 'rotation':
            cols = np.degrees(rotations.to_rotvec(value))
        else:
            cols = np.ravel(value)
        if name == 'epoch_window_s':
            cols = np.round(cols)
            drawn[name] = cols
        for c, v in zip(disp.columns(), cols):
            run.inputs[c] = int(v) if name == 'epoch_window_s' else float(v)
    _apply(drawn, dispersions, base, run)
    return run


def _nominal_rho_d(base, units):
    return np.array([base.plant['spacecraft/surfaces/%s/rho_d' % u] for u in units], dtype=float)


def _apply(drawn, dispersions, base, run):
    """Config leaves from the drawn values (plant-only, or both sides for the epoch)."""
    nominal = base.plant
    for name, value in drawn.items():
        disp = dispersions[name]
        p = disp.param
        if name in ('inertia_principal_kgm2', 'inertia_rotation_deg'):
            continue
        keys = disp.config_keys()
        if p.kind == 'rotation':
            A0 = np.asarray(nominal[p.key], dtype=float).reshape(3, 3)
            run.plant[p.key] = _floats(value @ A0)
        elif name == 'epoch_window_s':
            t0 = datetime.datetime.strptime(nominal[p.key], EPOCH_FORMAT)
            t = t0 + datetime.timedelta(seconds=int(value[0]))
            run.both[p.key] = t.strftime(EPOCH_FORMAT)
        elif p.units and p.length != p.units:  # per-axis offset of every jet's vector
            for k, row in zip(keys, value):
                run.plant[k] = _floats(np.asarray(nominal[k], dtype=float) + row)
        elif p.units:
            for k, v in zip(keys, value):
                run.plant[k] = _combine(p.kind, nominal[k], v)
        elif p.kind == 'scale':
            run.plant[p.key] = float(nominal[p.key] * value[0])
        elif len(value) == 1 and not isinstance(nominal[p.key], list):
            run.plant[p.key] = float(value[0])
        else:
            run.plant[p.key] = _floats(value)
    if 'inertia_principal_kgm2' in drawn or 'inertia_rotation_deg' in drawn:
        run.plant['spacecraft/inertia_kgm2'] = _inertia(drawn, nominal['spacecraft/inertia_kgm2'])


def _combine(kind, nominal, v):
    if kind == 'offset':
        return float(nominal + v)
    if kind == 'scale':
        return float(nominal * v)
    return float(v)


def _inertia(drawn, nominal9):
    p0, V = principal_axes(nominal9)
    p = drawn.get('inertia_principal_kgm2', p0)
    R = drawn.get('inertia_rotation_deg', np.eye(3))
    M = R @ V @ np.diag(p) @ V.T @ R.T
    return _floats((M + M.T) / 2.0)


def acceptance(disp, draws=400):
    """Fraction of draws of the inertia's principal moments that are physical."""
    rng = np.random.default_rng(12345)
    return float(np.mean([principal_ok(disp.draw(rng)) for _ in range(draws)]))


def parse(raw, base):
    """{name: Dispersion} in the table's order, validated against the base configuration."""
    if raw is None:
        return OrderedDict()
    if not isinstance(raw, dict):
        raise SpecError('dispersions', 'must be a map of parameter: distribution')
    out = OrderedDict()
    for name in raw:
        if name not in PARAMETERS:
            raise SpecError('dispersions.' + str(name),
                            'unknown parameter (known: %s)' % ', '.join(PARAMETERS))
    for name in PARAMETERS:
        if name in raw:
            out[name] = Dispersion(name, raw[name], base)
    if 'inertia_principal_kgm2' in out:
        a = acceptance(out['inertia_principal_kgm2'])
        if a < 0.5:
            raise SpecError('dispersions.inertia_principal_kgm2.sigma', '%.0f %% of the draws '
                            'violate the triangle inequality; narrow the distribution'
                            % (100 * (1 - a)))
    return out
