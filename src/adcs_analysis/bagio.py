"""One pass over a mission bag into numpy arrays.

Only rosbag is needed: messages are deserialised with the definitions stored in the bag
(read_messages(raw=False)), so the workspace's generated message classes are not imported.
Times are sim seconds, t = header.stamp - epoch; ticks are k = round(t / control_period).
"""

import os
import time

import numpy as np

import rosbag

# Logical name -> topic of the mission graph.
TOPICS = {
    'state': '/sim/state',
    'disturbances': '/sim/disturbances',
    'star_tracker': '/sensors/star_tracker',
    'attitude': '/fsw/attitude',
    'torque': '/fsw/torque_command',
    # What the hardware did, every tick in every recording profile (the allocator's own
    # /actuators/command is at 1 Hz in the default profile).
    'actuators': '/sim/applied_command',
    'mode': '/fsw/mode',
    'diagnostics': '/diagnostics',
}

# Column layout of each tabular topic: (field, width). 't' is always first.
COLUMNS = {
    'state': [('t', 1), ('tick', 1), ('A_BN', 9), ('omega_BN_B', 3), ('h_rw', 4),
              ('propellant_used', 1), ('lit_fraction', 1)],
    'disturbances': [('t', 1), ('gravity_gradient', 3), ('drag', 3), ('magnetic', 3),
                     ('srp', 3), ('total', 3)],
    'star_tracker': [('t', 1), ('valid', 1), ('sun_in_fov', 1), ('earth_in_fov', 1)],
    'attitude': [('t', 1), ('attitude_valid', 1), ('source', 1), ('A_BN', 9),
                 ('omega_BN_B', 3), ('time_since_fix', 1), ('gyro_bias_B', 3),
                 ('attitude_covariance', 9)],
    'torque': [('t', 1), ('mode', 1), ('actuators', 1), ('desaturate', 1), ('target', 1),
               ('A_TN', 9), ('error_angle', 1), ('sunlit', 1), ('torque_B', 3)],
    'actuators': [('t', 1), ('jet_on', 4), ('h_dot_rw', 4), ('propellant_rate', 1)],
    'lockstep': [('t', 1), ('tick', 1), ('late_commands', 1), ('rejected_commands', 1),
                 ('real_time_factor', 1)],
}

# Keys of the truth node's "lockstep" diagnostic status -> lockstep column.
LOCKSTEP_KEYS = {
    'tick': 'tick',
    'late commands': 'late_commands',
    'rejected commands': 'rejected_commands',
    'real-time factor': 'real_time_factor',
}


class BagError(Exception):
    """The bag cannot be read; the message is one line and says what to do."""


class Table(dict):
    """Named numpy columns of one topic, sorted by time, one row per tick (last one wins)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name)

    def __len__(self):
        return len(self['t'])

    def take(self, idx):
        """The rows idx (index array or boolean mask) as a new Table."""
        return Table((k, v[idx]) for k, v in self.items())


class ModeTransition(object):
    """One /fsw/mode message: t [s], mode, previous_mode, mode_name, reason."""

    def __init__(self, t, mode, previous_mode, mode_name, reason):
        self.t = t
        self.mode = mode
        self.previous_mode = previous_mode
        self.mode_name = mode_name
        self.reason = reason


class BagData(object):
    """Everything read from one bag.

    tables: name -> Table (absent if the topic is missing or unusable); transitions: list of
    ModeTransition; missing: topics absent or empty; unusable: topic -> reason; counts: topic ->
    messages in the bag; read_time_s: wall time of the pass.
    """

    def __init__(self, path):
        self.path = path
        self.size_bytes = 0
        self.tables = {}
        self.transitions = []
        self.missing = []
        self.unusable = {}
        self.counts = {}
        self.has_lockstep = False
        self.read_time_s = 0.0
        self.bag_start_s = float('nan')
        self.bag_end_s = float('nan')
        self.metadata = None  # dict of the adcs/metadata message, if the bag has one


METADATA_TOPIC = '/adcs/metadata'
METADATA_FIELDS = ('software_version', 'epoch_utc', 'control_period', 'duration',
                   'orbit_period', 'seed', 'actuators', 'wheel_max_momentum', 'jet_thrust',
                   'plant_config_yaml', 'onboard_config_yaml')


def read_metadata(path):
    """The bag's adcs/metadata message as a dict (None for bags recorded without one)."""
    bag = open_bag(path)
    try:
        for _, msg, _ in bag.read_messages(topics=[METADATA_TOPIC]):
            return dict((f, getattr(msg, f)) for f in METADATA_FIELDS)
    finally:
        bag.close()
    return None


def _vec(v):
    return (v.x, v.y, v.z)


def _row_state(m, t):
    return (t, m.tick) + tuple(m.A_BN) + _vec(m.omega_BN_B) + tuple(m.h_rw) + (
        m.propellant_used, m.lit_fraction)


def _row_disturbances(m, t):
    return (t,) + _vec(m.gravity_gradient) + _vec(m.drag) + _vec(m.magnetic) + _vec(
        m.srp) + _vec(m.total)


def _row_star_tracker(m, t):
    return (t, m.valid, m.sun_in_fov, m.earth_in_fov)


def _row_attitude(m, t):
    # Bags recorded before the MEKF carry neither the bias nor the covariance: zeros.
    bias = _vec(m.gyro_bias_B) if hasattr(m, 'gyro_bias_B') else (0.0, 0.0, 0.0)
    cov = tuple(m.attitude_covariance) if hasattr(m, 'attitude_covariance') else (0.0,) * 9
    return (t, m.attitude_valid, m.source) + tuple(m.A_BN) + _vec(m.omega_BN_B) + (
        m.time_since_fix,) + bias + cov


def _row_torque(m, t):
    return (t, m.mode, m.actuators, m.desaturate, m.target) + tuple(m.A_TN) + (
        m.error_angle, m.sunlit) + _vec(m.torque_B)


def _row_actuators(m, t):
    return (t,) + tuple(bool(j) for j in m.jet_on) + tuple(m.h_dot_rw) + (m.propellant_rate,)


_ROW_FUNCTIONS = {
    'state': _row_state,
    'disturbances': _row_disturbances,
    'star_tracker': _row_star_tracker,
    'attitude': _row_attitude,
    'torque': _row_torque,
    'actuators': _row_actuators,
}


def _to_float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float('nan')


def _lockstep_rows(m, t):
    rows = []
    for status in m.status:
        if 'lockstep' not in status.name:
            continue
        values = dict((kv.key, kv.value) for kv in status.values)
        row = [t]
        for key, column in LOCKSTEP_KEYS.items():
            row.append(_to_float(values.get(key)))
        rows.append(row)
    return rows


def build_table(name, rows, control_period_s):
    """Rows (tuples in COLUMNS[name] order) -> Table sorted by t, one row per tick."""
    columns = COLUMNS[name]
    width = sum(w for _, w in columns)
    data = np.array(rows, dtype=float).reshape(-1, width)
    order = np.argsort(data[:, 0], kind='stable')
    data = data[order]
    ticks = np.round(data[:, 0] / control_period_s).astype(np.int64)
    if len(ticks):
        # keep the last message of each tick
        keep = np.ones(len(ticks), dtype=bool)
        keep[:-1] = ticks[1:] != ticks[:-1]
        data, ticks = data[keep], ticks[keep]
    table = Table()
    col = 0
    for field, w in columns:
        table[field] = data[:, col] if w == 1 else data[:, col:col + w]
        col += w
    table['k'] = ticks
    for field in ('A_BN', 'A_TN', 'attitude_covariance'):
        if field in table:
            table[field] = table[field].reshape(-1, 3, 3)
    return table


def open_bag(path):
    """rosbag.Bag(path) or BagError with a one-line message and reindex advice."""
    if not os.path.exists(path):
        raise BagError('%s: no such file' % path)
    advice = ('if it is a truncated or unfinished recording, try `rosbag reindex %s` '
              '(it writes a .orig.bag backup)' % path)
    try:
        return rosbag.Bag(path, 'r')
    except rosbag.ROSBagUnindexedException:
        raise BagError('%s: bag is unindexed (truncated or still being recorded); %s'
                       % (path, advice))
    except Exception as e:  # rosbag raises many types on garbage; never show a traceback
        raise BagError('%s: not a readable bag (%s: %s); %s'
                       % (path, type(e).__name__, str(e).strip() or 'no detail', advice))


def read_bag(path, control_period_s, epoch_unix_s, metadata=None):
    """Reads the TOPICS of the bag at path in one pass; raises BagError if unreadable."""
    start = time.time()
    data = BagData(path)
    data.metadata = metadata
    data.size_bytes = os.path.getsize(path) if os.path.exists(path) else 0
    bag = open_bag(path)
    try:
        try:
            info = bag.get_type_and_topic_info().topics
            data.bag_start_s = bag.get_start_time() - epoch_unix_s
            data.bag_end_s = bag.get_end_time() - epoch_unix_s
        except Exception as e:
            raise BagError('%s: cannot read the bag index (%s: %s); try `rosbag reindex %s`'
                           % (path, type(e).__name__, e, path))
        name_of = {}
        for name, topic in TOPICS.items():
            count = info[topic].message_count if topic in info else 0
            data.counts[topic] = count
            if count == 0:
                data.missing.append(topic)
            else:
                name_of[topic] = name
        rows = dict((name, []) for name in list(_ROW_FUNCTIONS) + ['lockstep'])
        try:
            for topic, msg, _ in bag.read_messages(topics=sorted(name_of)):
                name = name_of.get(topic)
                if name is None:
                    continue
                try:
                    stamp = msg.header.stamp
                    # sim seconds to the microsecond (stamps carry float noise ~1e-7 s)
                    t = round(stamp.secs - epoch_unix_s + 1e-9 * stamp.nsecs, 6)
                    if name == 'mode':
                        data.transitions.append(ModeTransition(
                            t, int(msg.mode), int(msg.previous_mode), str(msg.mode_name),
                            str(msg.reason)))
                    elif name == 'diagnostics':
                        rows['lockstep'].extend(_lockstep_rows(msg, t))
                    else:
                        rows[name].append(_ROW_FUNCTIONS[name](msg, t))
                except (AttributeError, TypeError, ValueError) as e:
                    data.unusable[topic] = 'unexpected message layout (%s)' % e
                    del name_of[topic]
        except Exception as e:  # corrupt chunk, truncated record, bad definition
            raise BagError('%s: reading failed (%s: %s); the bag may be corrupt, try '
                           '`rosbag reindex %s` or `rosbag check %s`'
                           % (path, type(e).__name__, str(e).strip() or 'no detail', path, path))
    finally:
        bag.close()
    for name in _ROW_FUNCTIONS:
        topic = TOPICS[name]
        if topic in name_of and rows[name]:
            data.tables[name] = build_table(name, rows[name], control_period_s)
    if TOPICS['diagnostics'] in name_of:
        if rows['lockstep']:
            data.has_lockstep = True
            data.tables['lockstep'] = build_table('lockstep', rows['lockstep'],
                                                  control_period_s)
    data.transitions.sort(key=lambda tr: tr.t)
    data.read_time_s = time.time() - start
    return data

