"""Reads ROS bags (format 2.0) into numpy arrays, without a Python object per message.

rosbag.Bag builds a Time object for every index entry when it opens a bag and a message object
for every message it reads: most of the 6 s a default-mission bag took to read. Here the index
section gives the connections and the chunks, the index-data records after each chunk give the
positions of its messages as numpy arrays, and the messages of a topic whose definition (the
one stored in the bag) has a fixed size after its std_msgs/Header are decoded all at once
through a numpy structured dtype built from that definition. Other messages (strings,
variable-length arrays) are deserialised one by one with the genpy class of their definition,
as rosbag does.

Unsupported is raised for anything this reader does not handle: other bag versions,
encryption, unindexed or truncated bags, unknown compression, records that are not where the
index says. It is not a verdict on the bag: the caller then reads it with rosbag, which reads
or reports it.
"""

import bz2
import collections
import heapq
import operator
import struct

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

import genmsg
import genmsg.msgs
import genpy
import genpy.dynamic

try:
    import lz4.frame  # python3-lz4 (a dependency of matplotlib's fonttools): 3x roslz4's speed
    _lz4_decompress = lz4.frame.decompress
except ImportError:  # the same LZ4 frames, with rosbag's own decoder
    import roslz4
    _lz4_decompress = roslz4.decompress

VERSION_LINE = b'#ROSBAG V2.0\n'
OP_MSG_DATA, OP_FILE_HEADER, OP_INDEX_DATA, OP_CHUNK, OP_CHUNK_INFO, OP_CONNECTION = (
    0x02, 0x03, 0x04, 0x05, 0x06, 0x07)
DECOMPRESS = {'none': bytes, 'lz4': _lz4_decompress, 'bz2': bz2.decompress}
HEADER_TYPE = 'std_msgs/Header'
HEADER_SIZE = 16  # seq, stamp.secs, stamp.nsecs, length of frame_id (then frame_id)

# ROS primitive types -> numpy (little-endian, packed as serialised).
PRIMITIVE_DTYPES = {
    'bool': '?', 'int8': 'i1', 'byte': 'i1', 'uint8': 'u1', 'char': 'u1',
    'int16': '<i2', 'uint16': '<u2', 'int32': '<i4', 'uint32': '<u4',
    'int64': '<i8', 'uint64': '<u8', 'float32': '<f4', 'float64': '<f8',
    'time': [('secs', '<u4'), ('nsecs', '<u4')],
    'duration': [('secs', '<i4'), ('nsecs', '<i4')],
}
INDEX_ENTRY = np.dtype([('secs', '<u4'), ('nsecs', '<u4'), ('offset', '<u4')])

Connection = collections.namedtuple('Connection', 'id topic datatype md5sum msg_def')
Chunk = collections.namedtuple('Chunk', 'pos start_time end_time counts')  # times (secs, nsecs)


class Unsupported(Exception):
    """Not a bag this reader handles; the message says why (rosbag may still read it)."""


def fixed_dtype(msg_class, classes, skip_header=False):
    """The numpy dtype of a genpy message class, or None if its size varies (strings,
    unbounded arrays). classes: type name -> genpy class of the nested types. skip_header:
    the dtype of the fields after a leading std_msgs/Header (None if there is none)."""
    slots = list(zip(msg_class.__slots__, msg_class._slot_types))
    if skip_header:
        if not slots or slots[0][1] != HEADER_TYPE:
            return None
        slots = slots[1:]
    fields = []
    for name, slot_type in slots:
        base, is_array, length = genmsg.msgs.parse_type(slot_type)
        if base in PRIMITIVE_DTYPES:
            dtype = np.dtype(PRIMITIVE_DTYPES[base])
        elif base in classes and base != HEADER_TYPE:
            dtype = fixed_dtype(classes[base], classes)
        else:  # string, Header (a string inside) or an unknown type
            dtype = None
        if dtype is None or (is_array and length is None):
            return None
        fields.append((name, (dtype, length)) if is_array else (name, dtype))
    return np.dtype(fields)


_CLASSES = {}  # (type, md5sum) -> genpy classes of its definition


def message_classes(connection):
    """genpy classes of a connection's definition, type name -> class (rosbag generates them
    the same way; it only warns about an md5sum mismatch, this reader leaves it to rosbag)."""
    key = (connection.datatype, connection.md5sum)
    if key not in _CLASSES:
        try:
            classes = genpy.dynamic.generate_dynamic(connection.datatype, connection.msg_def)
        except (genmsg.InvalidMsgSpec, genmsg.MsgGenerationException) as e:
            raise Unsupported('definition of %s: %s' % (connection.datatype, e))
        if classes[connection.datatype]._md5sum != connection.md5sum:
            raise Unsupported('the definition of %s does not match its md5sum'
                              % connection.datatype)
        _CLASSES[key] = classes
    return _CLASSES[key]


def _fields(header):
    """Fields of a record header (bytes): name -> value bytes."""
    fields, pos = {}, 0
    while pos < len(header):
        (size,) = struct.unpack_from('<I', header, pos)
        name, sep, value = header[pos + 4:pos + 4 + size].partition(b'=')
        if not sep or pos + 4 + size > len(header):
            raise Unsupported('malformed record header')
        fields[name.decode()] = value
        pos += 4 + size
    return fields


def _uint(fields, name, fmt='<I'):
    try:
        return struct.unpack(fmt, fields[name])[0]
    except (KeyError, struct.error):
        raise Unsupported('record without a valid "%s" field' % name)


def _read_sized(f):
    """The bytes of a length-prefixed field at the file position."""
    size = f.read(4)
    data = f.read(struct.unpack('<I', size)[0]) if len(size) == 4 else b''
    if len(size) < 4 or len(data) < struct.unpack('<I', size)[0]:
        raise Unsupported('file ends inside a record')
    return data


def _read_record(f, op):
    """(header fields, data) of the record at the file position, which must have code op."""
    fields = _fields(_read_sized(f))
    if _uint(fields, 'op', '<B') != op:
        raise Unsupported('expected a record with op %d' % op)
    return fields, _read_sized(f)


def _rows(buf, pos, size):
    """The bytes buf[p:p + size] for every p in pos, as an (n, size) uint8 array."""
    return sliding_window_view(buf, size)[pos]


def _u32(buf, pos):
    return _rows(buf, pos, 4).view('<u4').reshape(-1).astype(np.int64)


def _record_ops(buf, pos):
    """Op code of the records starting at positions pos of buf (-1: the header has none)."""
    field = pos + 4
    end = field + _u32(buf, pos)
    ops = np.full(len(pos), -1, dtype=np.int64)
    todo = np.arange(len(pos))
    op_name = np.frombuffer(b'op=', np.uint8)
    while len(todo):
        at = field[todo]
        size = _u32(buf, at)
        is_op = (size == 4) & np.all(_rows(buf, at + 4, 3) == op_name, axis=1)
        ops[todo[is_op]] = buf[at[is_op] + 7]
        field[todo] = at + 4 + size
        todo = todo[~is_op & (field[todo] < end[todo])]
    return ops


def _message_data(buf, pos):
    """(data position, data length) of the message-data records at positions pos, after the
    connection records that may come first (rosbag skips them too)."""
    pos = np.array(pos, dtype=np.int64)
    while True:
        ops = _record_ops(buf, pos)
        before = np.flatnonzero(ops == OP_CONNECTION)
        if not len(before):
            break
        header_end = pos[before] + 4 + _u32(buf, pos[before])
        pos[before] = header_end + 4 + _u32(buf, header_end)
    if np.any(ops != OP_MSG_DATA):
        raise Unsupported('an index entry does not point at a message')
    header_end = pos + 4 + _u32(buf, pos)
    return header_end + 4, _u32(buf, header_end)


def body_dtype(connection):
    """The dtype of a connection's messages after their std_msgs/Header; Unsupported if they
    have none or their size varies."""
    classes = message_classes(connection)
    dtype = fixed_dtype(classes[connection.datatype], classes, skip_header=True)
    if dtype is None:
        raise Unsupported('%s: no fixed layout after a header' % connection.topic)
    return dtype


class Messages(object):
    """The messages of one topic, in rosbag's reading order.

    Decoded by numpy (a topic read as fixed): secs, nsecs (header stamps) and body (structured
    array of the fields after the header); objects is None. Otherwise objects (genpy messages)
    and the others are None.
    """

    def __init__(self, objects=None, secs=None, nsecs=None, body=None):
        self.objects = objects
        self.secs = secs
        self.nsecs = nsecs
        self.body = body

    def __len__(self):
        return len(self.objects if self.objects is not None else self.body)


class _ConnectionMessages(object):
    """The messages of one connection, gathered chunk by chunk into arrays of the length the
    chunk infos give: receive times [ns] and either header stamps and bodies (fixed layout)
    or the serialised messages."""

    def __init__(self, connection, count, fixed):
        self.connection = connection
        self.count = count
        self.added = 0
        self.times = np.empty(count, np.int64)
        self.dtype = body_dtype(connection) if fixed else None
        if self.dtype is not None:
            self.stamps = np.empty((count, 2), np.uint32)  # secs, nsecs
            self.bodies = np.empty((count, self.dtype.itemsize), np.uint8)
        self.payloads = []

    def add(self, buf, entries, pos, size):
        """The messages of a chunk (buf) at pos (of length size), entries their index."""
        start, end = self.added, self.added + len(pos)
        if end > self.count:
            raise Unsupported('%s: more messages than counted' % self.connection.topic)
        self.added = end
        self.times[start:end] = entries['secs'].astype(np.int64) * 1000000000 + entries['nsecs']
        if self.dtype is None:
            self.payloads.extend(buf[p:p + n].tobytes() for p, n in zip(pos.tolist(),
                                                                        size.tolist()))
            return
        if np.any(size < HEADER_SIZE):
            raise Unsupported('%s: message shorter than its header' % self.connection.topic)
        header = _rows(buf, pos, HEADER_SIZE).view('<u4')
        body_pos = pos + HEADER_SIZE + header[:, 3]
        if np.any(pos + size != body_pos + self.dtype.itemsize):
            raise Unsupported('%s: message size differs from its definition'
                              % self.connection.topic)
        self.stamps[start:end] = header[:, 1:3]
        self.bodies[start:end] = _rows(buf, body_pos, self.dtype.itemsize)

    def check_complete(self):
        if self.added != self.count:
            raise Unsupported('%s: fewer messages than counted' % self.connection.topic)

    def objects(self):
        msg_type = message_classes(self.connection)[self.connection.datatype]
        out = []
        for payload in self.payloads:
            msg = msg_type()
            try:
                msg.deserialize(payload)
            except genpy.DeserializationError as e:
                raise Unsupported('%s: %s' % (self.connection.topic, e))
            out.append(msg)
        return out


def _topic_messages(parts):
    """Messages of the _ConnectionMessages of one topic (in connection order)."""
    for p in parts:
        p.check_complete()
    order = _merge_order([p.times for p in parts])
    if parts[0].dtype is None:
        objects = [m for p in parts for m in p.objects()]
        return Messages(objects=[objects[i] for i in order] if order is not None else objects)
    if len(set(p.dtype for p in parts)) > 1:
        raise Unsupported('%s: connections of different layouts' % parts[0].connection.topic)
    stamps, bodies = parts[0].stamps, parts[0].bodies
    if order is not None:
        stamps = np.concatenate([p.stamps for p in parts])[order]
        bodies = np.concatenate([p.bodies for p in parts])[order]
    return Messages(secs=stamps[:, 0], nsecs=stamps[:, 1],
                    body=bodies.view(parts[0].dtype).reshape(-1))


class BagFile(object):
    """An indexed version 2.0 bag: connections, chunks and the messages of chosen topics.

    connections: id -> Connection (those with messages); chunks: list of Chunk, file order.
    Raises Unsupported when opening a bag it does not handle.
    """

    def __init__(self, path):
        self.path = path
        try:
            self._file = open(path, 'rb')
        except OSError as e:
            raise Unsupported(str(e))
        try:
            self._read_index()
        except (struct.error, ValueError, KeyError, OSError) as e:
            self.close()
            raise Unsupported('%s: %s' % (type(e).__name__, e))
        except Unsupported:
            self.close()
            raise

    def close(self):
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _read_index(self):
        f = self._file
        if f.readline() != VERSION_LINE:
            raise Unsupported('not a version 2.0 bag')
        header, _ = _read_record(f, OP_FILE_HEADER)
        if 'encryptor' in header:
            raise Unsupported('encrypted bag')
        index_pos = _uint(header, 'index_pos', '<Q')
        if index_pos == 0:
            raise Unsupported('unindexed bag')
        f.seek(index_pos)
        connections = []
        for _ in range(_uint(header, 'conn_count')):
            fields, data = _read_record(f, OP_CONNECTION)
            conn = _fields(data)
            connections.append(Connection(
                _uint(fields, 'conn'), fields['topic'].decode(), conn['type'].decode(),
                conn['md5sum'].decode(), conn['message_definition'].decode()))
        self.chunks = []
        for _ in range(_uint(header, 'chunk_count')):
            fields, data = _read_record(f, OP_CHUNK_INFO)
            if _uint(fields, 'ver') != 1:
                raise Unsupported('unknown chunk info version')
            counts = np.frombuffer(data, '<u4', 2 * _uint(fields, 'count')).reshape(-1, 2)
            self.chunks.append(Chunk(_uint(fields, 'chunk_pos', '<Q'),
                                     struct.unpack('<II', fields['start_time']),
                                     struct.unpack('<II', fields['end_time']),
                                     dict(counts.tolist())))
        # like rosbag: connections without messages do not count
        used = set(c for chunk in self.chunks for c, n in chunk.counts.items() if n)
        self.connections = dict((c.id, c) for c in connections if c.id in used)

    def _count(self, connection_id):
        return sum(chunk.counts.get(connection_id, 0) for chunk in self.chunks)

    def message_count(self, topic):
        """Messages of a topic, from the chunk infos (as rosbag's get_type_and_topic_info)."""
        return sum(self._count(c.id) for c in self.connections.values() if c.topic == topic)

    def start_time(self):
        """rosbag's Bag.get_start_time(): the start of the first chunk [UNIX s]."""
        if not self.chunks:
            raise Unsupported('no messages')
        secs, nsecs = self.chunks[0].start_time
        return float(secs) + float(nsecs) / 1e9

    def end_time(self):
        if not self.chunks:
            raise Unsupported('no messages')
        secs, nsecs = self.chunks[-1].end_time
        return float(secs) + float(nsecs) / 1e9

    def _chunk_data(self, chunk):
        """(decompressed data, {connection id: index entries}) of a chunk."""
        f = self._file
        f.seek(chunk.pos)
        fields, data = _read_record(f, OP_CHUNK)
        compression = fields.get('compression', b'').decode()
        if compression not in DECOMPRESS:
            raise Unsupported('unknown compression %r' % compression)
        data = DECOMPRESS[compression](data)
        if len(data) != _uint(fields, 'size'):
            raise Unsupported('chunk size differs from its header')
        index = {}
        for _ in range(len(chunk.counts)):
            fields, entries = _read_record(f, OP_INDEX_DATA)
            if _uint(fields, 'ver') != 1:
                raise Unsupported('unknown index version')
            index[_uint(fields, 'conn')] = np.frombuffer(entries, INDEX_ENTRY,
                                                         _uint(fields, 'count'))
        return data, index

    def read(self, topics, fixed=()):
        """topic -> Messages of those topics that have messages; the topics in fixed are
        decoded by numpy (Unsupported if their layout is not fixed), the others by genpy."""
        try:
            return self._read(topics, fixed)
        except (struct.error, ValueError, IndexError, RuntimeError, OSError) as e:
            raise Unsupported('%s: %s' % (type(e).__name__, e))

    def _read(self, topics, fixed):
        parts = dict((c.id, _ConnectionMessages(c, self._count(c.id), c.topic in fixed))
                     for c in self.connections.values() if c.topic in topics)
        for chunk in self.chunks:
            ids = [i for i in parts if i in chunk.counts]
            if not ids:
                continue
            data, index = self._chunk_data(chunk)
            buf = np.frombuffer(data, np.uint8)
            entries = [index.get(i, np.zeros(0, INDEX_ENTRY)) for i in ids]
            pos, size = _message_data(buf, np.concatenate([e['offset'] for e in entries]))
            ends = np.cumsum([len(e) for e in entries])
            for i, e, p, n in zip(ids, entries, np.split(pos, ends), np.split(size, ends)):
                parts[i].add(buf, e, p, n)
        by_topic = collections.OrderedDict()
        for part in parts.values():
            if part.count:
                by_topic.setdefault(part.connection.topic, []).append(part)
        return dict((topic, _topic_messages(p)) for topic, p in by_topic.items())


def _merge_order(times):
    """Order in which rosbag reads the concatenation of lists of receive times (one list per
    connection, in its index order): heapq.merge by time, ties in list order. None if that is
    the concatenation itself (one connection)."""
    if len(times) == 1:
        return None
    starts = np.cumsum([0] + [len(t) for t in times[:-1]])
    lists = [zip(t.tolist(), range(s, s + len(t))) for t, s in zip(times, starts)]
    return [i for _, i in heapq.merge(*lists, key=operator.itemgetter(0))]
