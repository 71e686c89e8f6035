"""The few project configuration values the analysis needs, read from the project's config/."""

import calendar
import datetime
import math
import os

import numpy as np
import yaml


def _default_config_dir():
    """<project>/config next to scripts/ (source tree), else the installed package's share."""
    here = os.path.normpath(
        os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', 'config'))
    if os.path.isdir(here):
        return here
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path('cubesat_adcs'), 'config')
    except Exception:  # rospkg missing or package not on ROS_PACKAGE_PATH: report `here`
        return here


DEFAULT_CONFIG_DIR = _default_config_dir()


class ConfigError(Exception):
    """A configuration file or key is missing or invalid; the message names the file and key."""


class AnalysisConfig(object):
    """Values from config/*.yaml in SI units.

    inertia_kgm2 (3x3), wheel_max_momentum_nms, epoch_unix_s, control_period_s, orbit_period_s.
    """

    def __init__(self, inertia_kgm2, wheel_max_momentum_nms, epoch_unix_s, control_period_s,
                 orbit_period_s):
        self.inertia_kgm2 = np.asarray(inertia_kgm2, dtype=float).reshape(3, 3)
        self.wheel_max_momentum_nms = float(wheel_max_momentum_nms)
        self.epoch_unix_s = float(epoch_unix_s)
        self.control_period_s = float(control_period_s)
        self.orbit_period_s = float(orbit_period_s)


def _load(config_dir, stem):
    path = os.path.join(config_dir, stem + '.yaml')
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ConfigError('cannot read %s: %s' % (path, e))
    if not isinstance(doc, dict) or stem not in doc:
        raise ConfigError('%s: missing top-level key "%s"' % (path, stem))
    return path, doc[stem]


def _get(path, node, dotted):
    for key in dotted.split('.'):
        if not isinstance(node, dict) or key not in node:
            raise ConfigError('%s: missing key "%s"' % (path, dotted))
        node = node[key]
    return node


def orbit_period_s(earth_radius_km, mu_km3_s2, pericenter_altitude_km, apocenter_altitude_km):
    """Keplerian period 2 pi sqrt(a^3 / mu) [s], a = R + (h_p + h_a) / 2."""
    a_km = earth_radius_km + 0.5 * (pericenter_altitude_km + apocenter_altitude_km)
    return 2.0 * math.pi * math.sqrt(a_km ** 3 / mu_km3_s2)


def epoch_unix_s(epoch_utc):
    """UNIX seconds of an ISO-8601 UTC instant such as "2024-09-22T12:44:00"."""
    dt = datetime.datetime.strptime(str(epoch_utc), '%Y-%m-%dT%H:%M:%S')
    return float(calendar.timegm(dt.timetuple()))


def load_config(config_dir=DEFAULT_CONFIG_DIR):
    """Reads spacecraft, actuators, mission and orbit YAML from config_dir."""
    sc_path, sc = _load(config_dir, 'spacecraft')
    inertia = _get(sc_path, sc, 'inertia_kgm2')
    if len(inertia) != 9:
        raise ConfigError('%s: spacecraft.inertia_kgm2 must have 9 entries' % sc_path)
    act_path, act = _load(config_dir, 'actuators')
    h_max = _get(act_path, act, 'wheels.max_momentum_nms')
    mi_path, mission = _load(config_dir, 'mission')
    epoch = epoch_unix_s(_get(mi_path, mission, 'epoch_utc'))
    dt = _get(mi_path, mission, 'control_period_s')
    or_path, orbit = _load(config_dir, 'orbit')
    period = orbit_period_s(_get(or_path, orbit, 'earth_radius_km'),
                            _get(or_path, orbit, 'mu_km3_s2'),
                            _get(or_path, orbit, 'pericenter_altitude_km'),
                            _get(or_path, orbit, 'apocenter_altitude_km'))
    return AnalysisConfig(inertia, h_max, epoch, dt, period)


def _parse_flat(text):
    """The "key: value" lines of MissionMetadata.*_config_yaml -> {key: value}."""
    values = {}
    for line in text.splitlines():
        if ': ' in line:
            key, value = line.split(': ', 1)
            values[key] = yaml.safe_load(value)
    return values


def from_metadata(meta):
    """The AnalysisConfig of a recorded run, from its adcs/metadata message (a dict with the
    MissionMetadata fields): the values the run actually used, not today's config/."""
    plant = _parse_flat(meta['plant_config_yaml'])
    try:
        inertia = plant['spacecraft/inertia_kgm2']
    except KeyError:
        raise ConfigError('adcs/metadata: plant_config_yaml has no spacecraft/inertia_kgm2')
    return AnalysisConfig(inertia, meta['wheel_max_momentum'], epoch_unix_s(meta['epoch_utc']),
                          meta['control_period'], meta['orbit_period'])
