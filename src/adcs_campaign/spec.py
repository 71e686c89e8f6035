"""Loading and validating a campaign spec (YAML) before anything runs.

    name: default                  # optional label
    description: ...               # optional
    seed: 2024                     # campaign master seed (integer >= 0)
    confidence: 0.9                # default confidence of percentile requirements
    run_timeout_s: 600             # optional; default 10 x the measured nominal run
    mission:
      duration_s: 8237             # simulated time per run (omit: the configuration's)
      actuators: wheels_and_jets   # wheels_and_jets | jets
      estimator: mekf              # mekf | wahba (omit: the configuration's)
      config_dir: ../              # base configuration (default: the package's config/);
                                   # relative to the spec file
    dispersions: {...}             # see dispersions.py / distributions.py
    requirements: {...}            # see requirements.py

Every error is a SpecError naming the dotted key. Numbers such as 1e-3 are read as floats
(YAML 1.2 style; PyYAML alone would read them as strings).
"""

import json
import os
import re

import yaml

from . import dispersions as dispersions_mod
from . import faults as faults_mod
from . import paths
from . import requirements as requirements_mod
from .baseconfig import BaseConfig
from .distributions import is_number
from .errors import CampaignError, SpecError

TOP_KEYS = ('name', 'description', 'seed', 'confidence', 'run_timeout_s', 'mission',
            'dispersions', 'faults', 'requirements')
MISSION_KEYS = ('duration_s', 'actuators', 'estimator', 'config_dir')
ACTUATORS = ('wheels_and_jets', 'jets')
ESTIMATORS = ('mekf', 'wahba')


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads 1e-3 and 5E+2 as floats."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'''^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                   |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                   |\.[0-9_]+(?:[eE][-+][0-9]+)?
                   |[-+]?\.(?:inf|Inf|INF)
                   |\.(?:nan|NaN|NAN))$''', re.X),
    list('-+0123456789.'))


def load_yaml(text, name):
    try:
        doc = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as e:
        raise SpecError('', '%s: YAML syntax error: %s' % (name, e))
    if not isinstance(doc, dict):
        raise SpecError('', '%s: the top level must be a map' % name)
    return doc


class Spec(object):
    """A validated spec: seed, confidence, run_timeout_s, mission (dict), base (BaseConfig),
    dispersions ({name: Dispersion}), requirements ([Requirement]), raw (the document with
    config_dir made absolute: what the database stores)."""

    def __init__(self, raw, base=None):
        _check_keys('', raw, TOP_KEYS)
        self.name = _text(raw, 'name', 'campaign')
        self.description = _text(raw, 'description', '')
        self.seed = _integer(raw, 'seed')
        self.confidence = requirements_mod.DEFAULT_CONFIDENCE
        if 'confidence' in raw:
            self.confidence = requirements_mod._confidence('confidence', raw['confidence'])
        self.run_timeout_s = None
        if raw.get('run_timeout_s') is not None:
            self.run_timeout_s = _positive(raw, 'run_timeout_s', 'run_timeout_s')
        self.mission = _mission(raw.get('mission') or {})
        self.base = base or BaseConfig.from_directory(self.mission['config_dir'])
        self.dispersions = dispersions_mod.parse(raw.get('dispersions'), self.base)
        self.faults = faults_mod.FaultSpec(raw['faults']) if raw.get('faults') is not None \
            else None
        self.requirements = requirements_mod.parse(raw.get('requirements'), self.confidence)
        self.raw = dict(raw, mission=dict(raw.get('mission') or {},
                                          config_dir=self.mission['config_dir']))

    def to_json(self):
        return json.dumps(self.raw, sort_keys=True)

    def sample(self, run_id):
        run = dispersions_mod.sample_run(self.dispersions, self.base, self.seed, run_id)
        if self.faults is not None:  # the truth's only: the flight software is not told
            event = self.faults.draw(self.seed, run_id)
            run.inputs.update(event.inputs())
            run.plant['mission/faults'] = event.specs()
        return run

    def required_metrics(self):
        """The metrics every run must have, and (metric, fault kind) for those required of
        the runs that injected that kind only."""
        plain = sorted(set(r.metric for r in self.requirements if r.fault_kind is None))
        return plain + sorted(set((r.metric, r.fault_kind) for r in self.requirements
                                  if r.fault_kind is not None and r.metric not in plain))


def _check_keys(prefix, node, allowed):
    for k in node:
        if k not in allowed:
            raise SpecError((prefix + '.' if prefix else '') + str(k),
                            'unknown key (allowed: %s)' % ', '.join(allowed))


def _text(node, key, default, prefix=''):
    value = node.get(key, default)
    if not isinstance(value, str):
        raise SpecError(prefix + key, 'must be a string, got %r' % (value,))
    return value


def _integer(node, key, prefix=''):
    if key not in node:
        raise SpecError(prefix + key, 'missing (the campaign master seed, an integer >= 0)')
    value = node[key]
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise SpecError(prefix + key, 'must be an integer >= 0, got %r' % (value,))
    return value


def _positive(node, key, name):
    value = node[key]
    if not is_number(value) or value <= 0:
        raise SpecError(name, 'must be a positive number, got %r' % (value,))
    return float(value)


def _mission(node, spec_dir=None):
    if not isinstance(node, dict):
        raise SpecError('mission', 'must be a map, got %r' % (node,))
    _check_keys('mission', node, MISSION_KEYS)
    out = {'duration_s': None, 'actuators': 'wheels_and_jets', 'estimator': None}
    if node.get('duration_s') is not None:
        out['duration_s'] = _positive(node, 'duration_s', 'mission.duration_s')
    for key, allowed in (('actuators', ACTUATORS), ('estimator', ESTIMATORS)):
        if key in node and node[key] not in allowed:
            raise SpecError('mission.' + key, 'must be one of %s, got %r'
                            % (', '.join(allowed), node[key]))
        out[key] = node.get(key, out[key])
    config_dir = node.get('config_dir') or paths.default_config_dir()
    if not isinstance(config_dir, str):
        raise SpecError('mission.config_dir', 'must be a path, got %r' % (config_dir,))
    if spec_dir and not os.path.isabs(config_dir):
        config_dir = os.path.join(spec_dir, config_dir)
    out['config_dir'] = os.path.abspath(config_dir)
    return out


def load(path):
    """A validated Spec from a YAML file (config_dir relative to the file's directory)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise CampaignError('--spec: cannot read %s: %s' % (path, e))
    raw = load_yaml(text, path)
    if 'dispersions_from' in raw:  # another spec's dispersions (stored resolved)
        if 'dispersions' in raw:
            raise SpecError('dispersions_from', 'give dispersions or dispersions_from, not both')
        other = raw.pop('dispersions_from')
        if not isinstance(other, str):
            raise SpecError('dispersions_from', 'must be a spec file, got %r' % (other,))
        other = os.path.join(os.path.dirname(os.path.abspath(path)), other)
        try:
            with open(other) as f:
                raw['dispersions'] = load_yaml(f.read(), other).get('dispersions')
        except OSError as e:
            raise SpecError('dispersions_from', 'cannot read %s: %s' % (other, e))
    mission = raw.get('mission')
    if isinstance(mission, dict) and isinstance(mission.get('config_dir'), str):
        d = mission['config_dir']
        if not os.path.isabs(d):
            raw['mission'] = dict(mission, config_dir=os.path.normpath(
                os.path.join(os.path.dirname(os.path.abspath(path)), d)))
    spec = Spec(raw)
    spec.text = text
    return spec


def from_stored(raw_json, base):
    """The Spec a campaign stored (its base configuration from the database)."""
    spec = Spec(json.loads(raw_json), base=base)
    spec.text = None
    return spec
