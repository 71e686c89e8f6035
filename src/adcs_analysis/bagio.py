"""One pass over a mission bag into numpy arrays.

Messages are decoded with the definitions stored in the bag, so the workspace's generated
message classes are not imported. bagfile reads indexed bags, the tables' topics with numpy;
the bags it does not handle are read by rosbag (read_messages), message by message.
Times are sim seconds, t = header.stamp - epoch; ticks are k = round(t / control_period).
"""

import collections
import os
import time

import genpy
import numpy as np
from numpy.lib.recfunctions import structured_to_unstructured

import adcs_names as names

from . import bagfile

# Logical name -> topic of the mission graph, as the bag spells it (at the root namespace).
TOPICS = {k: names.absolute(v) for k, v in (
    ('state', names.topic.TRUTH_STATE),
    ('disturbances', names.topic.DISTURBANCES),
    ('star_tracker', names.topic.STAR_TRACKER),
    ('attitude', names.topic.ATTITUDE),
    ('torque', names.topic.TORQUE_COMMAND),
    # What the hardware did (the truth's ActuationRecord), every tick in every recording
    # profile (the allocator's own record fsw/allocation is at 1 Hz in the default profile).
    ('actuators', names.topic.APPLIED_COMMAND),
    ('mode', names.topic.MODE),
    ('diagnostics', names.topic.DIAGNOSTICS),
    # How the run and its recording ended (the last message of each counts).
    ('mission_status', names.topic.MISSION_STATUS),
    ('recorder', names.topic.RECORDER_STATUS),
)}
# Fields kept of the last message of these topics (BagData.mission_status, .recorder).
LAST_MESSAGE_FIELDS = {
    'mission_status': ('state', 'reason', 'ticks_done', 'ticks_total'),
    'recorder': ('state', 'recorded_through', 'final_tick', 'bag', 'reason', 'messages_written',
                 'messages_refused', 'topics', 'written', 'refused', 'ticks_missing'),
}
# The constants of MissionStatus and RecorderStatus the analysis reads.
MISSION_ABORTED = 3
RECORDER_FAILED, RECORDER_CLOSED = 1, 2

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
# Tables whose messages carry per-unit arrays (h_rw, jet_on, h_dot_rw: one element per wheel
# or jet, variable length): no fixed layout for numpy, so decoded message by message; each
# array must have its column width.
PER_UNIT_TABLES = ('state', 'actuators')
# Fields that bags recorded before the MEKF lack: zeros.
OPTIONAL_FIELDS = {'attitude': ('gyro_bias_B', 'attitude_covariance')}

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
    messages in the bag; read_time_s: wall time of the pass; reader: what read it.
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
        # dicts of the last sim/mission_status and adcs/recorder_status (LAST_MESSAGE_FIELDS)
        self.mission_status = None
        self.recorder = None
        self.reader = None  # 'bagfile', or 'rosbag (why bagfile could not)'


METADATA_TOPIC = names.absolute(names.topic.METADATA)
METADATA_FIELDS = ('software_version', 'epoch_utc', 'control_period', 'duration',
                   'orbit_period', 'seed', 'actuators', 'wheel_max_momentum', 'jet_thrust',
                   'plant_config_yaml', 'onboard_config_yaml')


def read_metadata(path):
    """The bag's adcs/metadata message as a dict (None for bags recorded without one)."""
    try:
        with bagfile.BagFile(path) as bag:
            messages = bag.read([METADATA_TOPIC]).get(METADATA_TOPIC)
            msg = messages.objects[0] if messages else None
    except bagfile.Unsupported:
        msg = _first_rosbag_message(path, METADATA_TOPIC)
    return None if msg is None else dict((f, getattr(msg, f)) for f in METADATA_FIELDS)


def _first_rosbag_message(path, topic):
    """The first message of topic read by rosbag, or None."""
    bag = open_bag(path)
    try:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            return msg
    finally:
        bag.close()
    return None


def _object_row(name, msg, t):
    """The COLUMNS[name] row of a deserialised message: nested messages (Vector3) and
    fixed-size arrays spread over their columns; OPTIONAL_FIELDS it lacks are zeros."""
    row = [t]
    for field, width in COLUMNS[name][1:]:
        if field in OPTIONAL_FIELDS.get(name, ()) and not hasattr(msg, field):
            row.extend([0.0] * width)
            continue
        value = getattr(msg, field)
        if isinstance(value, genpy.Message):
            row.extend(getattr(value, slot) for slot in value.__slots__)
        elif isinstance(value, (list, tuple, bytes)):
            if len(value) != width:
                raise ValueError('%s.%s has %d values, not %d'
                                 % (TOPICS[name], field, len(value), width))
            row.extend(value)
        else:
            row.append(value)
    return tuple(row)


def _float_columns(values):
    """A field of decoded messages (number, fixed-size array or nested message of numbers)
    as an (n, width) float array, its numbers in serialised order."""
    n = len(values)
    if values.dtype.names:
        return structured_to_unstructured(values, dtype=float).reshape(n, -1)
    if values.dtype.kind == 'b':  # a ROS bool is a byte, true if not 0 (genpy's bool())
        values = values.view(np.uint8) != 0
    return values.astype(float).reshape(n, -1)


def _record_rows(name, t, body):
    """The COLUMNS[name] rows, as one float array, of messages decoded by numpy (body: the
    structured array of their fields after the header)."""
    rows = np.empty((len(t), sum(w for _, w in COLUMNS[name])))
    rows[:, 0] = t
    col = 1
    for field, width in COLUMNS[name][1:]:
        if field in body.dtype.names:
            column = _float_columns(body[field])
        elif field in OPTIONAL_FIELDS.get(name, ()):
            column = np.zeros((len(t), width))
        else:
            raise bagfile.Unsupported('%s has no field %s' % (TOPICS[name], field))
        if column.shape[1] != width:
            raise bagfile.Unsupported('%s.%s has %d values, not %d'
                                      % (TOPICS[name], field, column.shape[1], width))
        rows[:, col:col + width] = column
        col += width
    return rows


def stamp_time(stamp, epoch_unix_s):
    """Sim seconds of a header stamp, to the microsecond (stamps carry float noise ~1e-7 s)."""
    return round(stamp.secs - epoch_unix_s + 1e-9 * stamp.nsecs, 6)


def stamp_times(secs, nsecs, epoch_unix_s):
    """stamp_time of arrays of stamps, the same floats."""
    return round_like_python(secs.astype(float) - epoch_unix_s + 1e-9 * nsecs.astype(float), 6)


def round_like_python(x, ndigits):
    """round(v, ndigits) of every v of the float array x, exactly: np.round (rint of v * 10**
    ndigits) differs where that product is within its rounding error of a half-integer, and
    those few are rounded by Python."""
    scaled = x * 10.0 ** ndigits
    out = np.round(x, ndigits)
    near_half = np.abs(scaled - np.floor(scaled) - 0.5) < 1e-3 + 8 * np.spacing(np.abs(scaled))
    unsure = np.flatnonzero(near_half)
    out[unsure] = [round(v, ndigits) for v in x[unsure].tolist()]
    return out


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
    """Rows (tuples in COLUMNS[name] order, or an array of them) -> Table sorted by t, one row
    per tick."""
    columns = COLUMNS[name]
    width = sum(w for _, w in columns)
    data = np.asarray(rows, dtype=float).reshape(-1, width)
    order = np.argsort(data[:, 0], kind='stable')
    if np.any(order != np.arange(len(order))):  # (the copy of a table in order takes time)
        data = data[order]
    ticks = np.round(data[:, 0] / control_period_s).astype(np.int64)
    if len(ticks):
        # keep the last message of each tick
        keep = np.ones(len(ticks), dtype=bool)
        keep[:-1] = ticks[1:] != ticks[:-1]
        if not keep.all():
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
    import rosbag  # 0.4 s to import: only for the bags bagfile leaves to it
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


def _select_topics(data, message_count):
    """Fills data.counts and data.missing; returns topic -> logical name of the topics to read."""
    name_of = {}
    for name, topic in TOPICS.items():
        count = message_count(topic)
        data.counts[topic] = count
        if count == 0:
            data.missing.append(topic)
        else:
            name_of[topic] = name
    return name_of


def _add_message(data, rows, name, msg, epoch_unix_s):
    """A deserialised message of the topic of logical name into data (mode transitions) or
    rows (table name -> list of rows)."""
    t = stamp_time(msg.header.stamp, epoch_unix_s)
    if name == 'mode':
        data.transitions.append(ModeTransition(
            t, int(msg.mode), int(msg.previous_mode), str(msg.mode_name), str(msg.reason)))
    elif name == 'diagnostics':
        rows['lockstep'].extend(_lockstep_rows(msg, t))
    elif name in LAST_MESSAGE_FIELDS:
        last = dict((f, getattr(msg, f)) for f in LAST_MESSAGE_FIELDS[name])
        if getattr(data, name) is None or t >= getattr(data, name)['t']:
            last['t'] = t
            setattr(data, name, last)
    else:
        rows[name].append(_object_row(name, msg, t))


def _read_indexed(path, epoch_unix_s):
    """(BagData, rows) read by bagfile: numpy decoding of the tables' topics, genpy for the
    others; bagfile.Unsupported if it cannot read the bag exactly as rosbag would."""
    data = BagData(path)
    data.reader = 'bagfile'
    rows = collections.defaultdict(list)
    with bagfile.BagFile(path) as bag:
        data.bag_start_s = bag.start_time() - epoch_unix_s
        data.bag_end_s = bag.end_time() - epoch_unix_s
        name_of = _select_topics(data, bag.message_count)
        messages = bag.read(list(name_of), fixed=[t for t, n in name_of.items()
                                                  if n in COLUMNS and n not in PER_UNIT_TABLES])
    for topic, name in name_of.items():
        m = messages[topic]
        if m.objects is None:
            rows[name] = _record_rows(name, stamp_times(m.secs, m.nsecs, epoch_unix_s), m.body)
            continue
        for msg in m.objects:
            try:
                _add_message(data, rows, name, msg, epoch_unix_s)
            except (AttributeError, TypeError, ValueError) as e:
                # rosbag's reading says which topic is unusable and reads the others
                raise bagfile.Unsupported('%s: unexpected message layout (%s)' % (topic, e))
    return data, rows


def _read_with_rosbag(path, epoch_unix_s):
    """(BagData, rows) read by rosbag, message by message; raises BagError if unreadable."""
    data = BagData(path)
    data.reader = 'rosbag'
    rows = collections.defaultdict(list)
    bag = open_bag(path)
    try:
        try:
            info = bag.get_type_and_topic_info().topics
            data.bag_start_s = bag.get_start_time() - epoch_unix_s
            data.bag_end_s = bag.get_end_time() - epoch_unix_s
        except Exception as e:
            raise BagError('%s: cannot read the bag index (%s: %s); try `rosbag reindex %s`'
                           % (path, type(e).__name__, e, path))
        name_of = _select_topics(
            data, lambda topic: info[topic].message_count if topic in info else 0)
        try:
            for topic, msg, _ in bag.read_messages(topics=sorted(name_of)):
                name = name_of.get(topic)
                if name is None:
                    continue
                try:
                    _add_message(data, rows, name, msg, epoch_unix_s)
                except (AttributeError, TypeError, ValueError) as e:
                    data.unusable[topic] = 'unexpected message layout (%s)' % e
                    del name_of[topic]
                    rows.pop('lockstep' if name == 'diagnostics' else name, None)
        except Exception as e:  # corrupt chunk, truncated record, bad definition
            raise BagError('%s: reading failed (%s: %s); the bag may be corrupt, try '
                           '`rosbag reindex %s` or `rosbag check %s`'
                           % (path, type(e).__name__, str(e).strip() or 'no detail', path, path))
    finally:
        bag.close()
    return data, rows


def read_bag(path, control_period_s, epoch_unix_s, metadata=None):
    """Reads the TOPICS of the bag at path in one pass; raises BagError if unreadable.

    bagfile reads indexed bags with numpy; anything it does not handle exactly as rosbag would
    (see bagfile.Unsupported) is read by rosbag (data.reader says which, and why).
    """
    start = time.time()
    try:
        data, rows = _read_indexed(path, epoch_unix_s)
    except bagfile.Unsupported as e:
        data, rows = _read_with_rosbag(path, epoch_unix_s)
        data.reader = 'rosbag (%s)' % e
    data.metadata = metadata
    data.size_bytes = os.path.getsize(path) if os.path.exists(path) else 0
    for name in COLUMNS:
        if len(rows.get(name, ())):
            data.tables[name] = build_table(name, rows[name], control_period_s)
    data.has_lockstep = 'lockstep' in data.tables
    data.transitions.sort(key=lambda tr: tr.t)
    data.read_time_s = time.time() - start
    return data
