"""One injected fault per run, drawn over kind, unit and start time (the spec's `faults:`),
and what the flight software made of it.

Spec form:
  faults:
    kinds: [jet_stuck_on, jet_stuck_off, wheel_failed, star_tracker_blackout,
            gyro_bias_step, wheel_failed+gyro_bias_step]   # default: all of them
    start_s: {low: 3000, high: 7500}      # uniform start time [s]
    blackout_duration_s: 300              # a star-tracker blackout lasts this long [s]
    bias_step_deg_s: 0.05                 # |gyro bias step| [deg/s], uniformly random axis

Run i draws its kind, unit (1..4, jets and wheels) and start from numpy's
`SeedSequence(seed, spawn_key=(i, 2))` (dispersions use spawn_key (i, 1, ...), so adding
faults to a spec leaves the other draws unchanged). The fault goes to the truth only, as
`plant: mission: faults:` of the run's overrides; the flight software is not told.

Outcome of a run (from adcs_sim's summary): the fault is DETECTED when the flight software
reacts to it after its start (a fault declaration, SAFE, or, for the star tracker blackout
and the gyro bias step, the estimator falling back on gyro propagation); ISOLATED when the
declaration names the injected unit and kind; pointing RESTORED when the error has stayed
below 1 deg (mission re-pointings aside) within one orbit of the start, or of the detection
for a latent fault (a jet stuck closed acts only when it is fired); a run that ends sooner
does not count.
"""

from collections import OrderedDict

import numpy as np

from .distributions import is_number
from .errors import SpecError

KINDS = ('jet_stuck_on', 'jet_stuck_off', 'wheel_failed', 'star_tracker_blackout',
         'gyro_bias_step', 'wheel_failed+gyro_bias_step')
WITH_UNIT = {'jet_stuck_on': 'jet', 'jet_stuck_off': 'jet', 'wheel_failed': 'wheel',
             'wheel_failed+gyro_bias_step': 'wheel'}
# The declaration that isolates each kind (toString(FaultDeclaration::Kind)); None: the
# flight software has no isolation for it (the estimator copes).
ISOLATED_AS = {'jet_stuck_on': 'jet_stuck_on', 'jet_stuck_off': 'jet_stuck_off',
               'wheel_failed': 'wheel_failed', 'wheel_failed+gyro_bias_step': 'wheel_failed',
               'star_tracker_blackout': None, 'gyro_bias_step': None}
KEYS = ('kinds', 'start_s', 'blackout_duration_s', 'bias_step_deg_s')
UNITS = 4
INPUT_COLUMNS = ('in_fault_kind', 'in_fault_unit', 'in_fault_start_s')


class FaultSpec(object):
    def __init__(self, raw):
        if not isinstance(raw, dict):
            raise SpecError('faults', 'must be a map (kinds, start_s, ...), got %r' % (raw,))
        for k in raw:
            if k not in KEYS:
                raise SpecError('faults.%s' % k, 'unknown key (known: %s)' % ', '.join(KEYS))
        kinds = raw.get('kinds', list(KINDS))
        if not isinstance(kinds, list) or not kinds:
            raise SpecError('faults.kinds', 'must be a non-empty list, got %r' % (kinds,))
        for k in kinds:
            if k not in KINDS:
                raise SpecError('faults.kinds', 'unknown kind %r (known: %s)'
                                % (k, ', '.join(KINDS)))
        self.kinds = list(kinds)
        start = raw.get('start_s')
        if not (isinstance(start, dict) and set(start) == {'low', 'high'}
                and is_number(start['low']) and is_number(start['high'])
                and 0 <= start['low'] <= start['high']):
            raise SpecError('faults.start_s', 'must be {low: T0, high: T1} with 0 <= T0 <= T1 '
                            '[s], got %r' % (start,))
        self.start_low, self.start_high = float(start['low']), float(start['high'])
        self.blackout_s = self._positive(raw, 'blackout_duration_s', 300.0)
        self.bias_deg_s = self._positive(raw, 'bias_step_deg_s', 0.05)

    @staticmethod
    def _positive(raw, key, default):
        v = raw.get(key, default)
        if not is_number(v) or v <= 0:
            raise SpecError('faults.' + key, 'must be a positive number, got %r' % (v,))
        return float(v)

    def draw(self, master_seed, run_id):
        """The run's FaultEvent (a pure function of the seed and the run id)."""
        rng = np.random.default_rng(np.random.SeedSequence(master_seed, spawn_key=(run_id, 2)))
        kind = self.kinds[int(rng.integers(len(self.kinds)))]
        unit = int(rng.integers(1, UNITS + 1))
        start = round(float(rng.uniform(self.start_low, self.start_high)), 1)
        axis = rng.standard_normal(3)
        bias = self.bias_deg_s * axis / np.linalg.norm(axis)
        return FaultEvent(kind, unit if kind in WITH_UNIT else 0, start, self.blackout_s,
                          [round(float(b), 6) for b in bias])


class FaultEvent(object):
    def __init__(self, kind, unit, start_s, blackout_s, bias_deg_s):
        self.kind, self.unit, self.start_s = kind, unit, start_s
        self.blackout_s, self.bias_deg_s = blackout_s, bias_deg_s

    def specs(self):
        """The mission/faults entries (config spelling, plant/faults.h)."""
        out = []
        for part in self.kind.split('+'):
            s = '%s start=%s' % (part, self.start_s)
            if part in ('jet_stuck_on', 'jet_stuck_off', 'wheel_failed'):
                s = '%s unit=%d start=%s' % (part, self.unit, self.start_s)
            elif part == 'star_tracker_blackout':
                s += ' duration=%s' % self.blackout_s
            elif part == 'gyro_bias_step':
                s += ' bias_deg_s=%s' % ','.join(repr(b) for b in self.bias_deg_s)
            out.append(s)
        return out

    def inputs(self):
        return OrderedDict(zip(INPUT_COLUMNS, (self.kind, self.unit, self.start_s)))


def outcome(row, declarations, orbit_s):
    """Per-run fault columns from the run's row (inputs and metrics) and its declarations
    (the summary's fault_declarations): detected, latency, isolated, restored."""
    kind, unit, start = row.get('in_fault_kind'), row.get('in_fault_unit'), row.get(
        'in_fault_start_s')
    if kind is None:
        return {}
    times = [d['t_s'] for d in declarations if d['t_s'] >= start]
    safe = row.get('first_safe_entry_s')
    if safe is not None and safe >= start:
        times.append(safe)
    if kind in ('star_tracker_blackout', 'gyro_bias_step'):
        gp = row.get('gyro_propagation_after_fault_s')
        if gp is not None and gp >= start:
            times.append(gp)
    detected = min(times) if times else None
    want = ISOLATED_AS[kind]
    isolated = None
    if want is not None:
        isolated = any(d['kind'] == want and d['unit'] == unit and d['t_s'] >= start
                       for d in declarations)
    wrong = [d for d in declarations if d['t_s'] >= start and
             (want is None or d['kind'] != want or d['unit'] != unit)]
    # A latent fault (a jet stuck closed shows only when it is fired) acts from its detection:
    # the orbit for the recovery counts from there.
    acted = start if detected is None else detected
    restored_s = row.get('pointing_restored_after_fault_s')
    if restored_s is not None:
        restored_s = max(0.0, restored_s - (acted - start))
    duration = row.get('duration_s')
    observed = duration is not None and duration - acted >= orbit_s
    return {
        'fault_detected': float(detected is not None),
        'fault_latency_s': None if detected is None else detected - start,
        'fault_isolated': None if isolated is None else float(isolated),
        'fault_wrong_isolations': float(len(wrong)),
        'fault_restored_within_orbit': (None if restored_s is None or not observed
                                        else float(restored_s < orbit_s)),
    }
