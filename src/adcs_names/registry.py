"""The registry of the graph's ROS names (names.yaml beside this file), read and validated.

A Registry holds one Section per kind of name (node, topic, service, frame, param), each
mapping a key to a name: `registry.topic.GYRO` or `registry.topic['gyro']` is "sensors/gyro".
The lists (REQUIRED_NODES, TICK_NODES, TOPIC_PUBLISHERS, ...) hold names, not keys; `mode` maps
each mode's name to its number (mode.SAFE == 6) and MODES lists the names in number order;
`mode_sets` maps each set of modes (mode_sets: pointing, detumbling) to its mode names in
number order, POINTING_MODES and DETUMBLING_MODES hold those sets' numbers.
Anything names.yaml holds that this module does not understand raises RegistryError naming the
key, so a misspelt section or a list entry that refers to no name never passes silently.
"""

import collections
import os
import re

import yaml

REGISTRY_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'names.yaml')

# YAML section -> (attribute / C++ namespace, what a name of it looks like).
_NAME = r'/?[a-z_]+(/[a-z_]+)*'
SECTIONS = collections.OrderedDict([
    ('nodes', ('node', r'[a-z_]+')),
    ('topics', ('topic', _NAME)),
    ('services', ('service', _NAME)),
    ('frames', ('frame', r'[a-z_]+')),
    ('params', ('param', _NAME)),
])
# List kind -> what its entries refer to.
LIST_KINDS = ('nodes', 'topic_nodes', 'strings')
# The lists the C++ and Python code use: each must be there.
REQUIRED_LISTS = ('required_nodes', 'tick_nodes', 'topic_publishers', 'event_topic_publishers',
                  'plant_namespaces', 'onboard_namespaces')
_KEY = re.compile(r'[a-z][a-z0-9_]*$')
_MODE = re.compile(r'[A-Z][A-Z0-9_]*$')


class RegistryError(ValueError):
    """names.yaml holds something malformed; the message names the file and the key."""


def absolute(name):
    """The name as a bag or the master spells it at the root namespace ('/' + relative name)."""
    return name if name.startswith('/') else '/' + name


Entry = collections.namedtuple('Entry', 'key name doc')
List = collections.namedtuple('List', 'key kind items doc')  # items: keys or strings
ModeSet = collections.namedtuple('ModeSet', 'key modes doc')  # modes: names, in number order


class Section:
    """The names of one kind: attribute KEY or item ['key'] -> name."""

    def __init__(self, kind, entries):
        self.kind = kind
        self.entries = collections.OrderedDict((e.key, e) for e in entries)

    def __getitem__(self, key):
        return self.entries[key].name

    def __getattr__(self, attr):
        entries = self.__dict__.get('entries', {})
        if attr.isupper() and attr.lower() in entries:
            return entries[attr.lower()].name
        raise AttributeError('no %s named %s in the registry' % (self.__dict__.get('kind'), attr))

    def __iter__(self):
        return iter(self.entries)

    def __len__(self):
        return len(self.entries)

    def keys(self):
        return list(self.entries)

    def values(self):
        return [e.name for e in self.entries.values()]

    def items(self):
        return [(e.key, e.name) for e in self.entries.values()]

    def key_of(self, name):
        """The key of a name (None if it is not one of this section)."""
        for e in self.entries.values():
            if e.name == name:
                return e.key
        return None


class Modes:
    """Mode name -> number: mode.SAFE, mode['SAFE']; name_of(number) the other way."""

    def __init__(self, numbers):
        self.numbers = collections.OrderedDict(sorted(numbers.items(), key=lambda kv: kv[1]))

    def __getitem__(self, name):
        return self.numbers[name]

    def __getattr__(self, name):
        numbers = self.__dict__.get('numbers', {})
        if name in numbers:
            return numbers[name]
        raise AttributeError('no mode %s in the registry' % name)

    def __iter__(self):
        return iter(self.numbers)

    def __len__(self):
        return len(self.numbers)

    def name_of(self, number):
        return list(self.numbers)[number]


class Registry:
    """names.yaml, validated: sections, lists, numbers and modes (module docstring)."""

    def __init__(self, data, where):
        self.where = where
        if not isinstance(data, dict):
            raise RegistryError('%s: not a mapping of sections' % where)
        known = set(SECTIONS) | {'lists', 'numbers', 'modes', 'mode_sets'}
        for section in data:
            if section not in known:
                raise RegistryError('%s: unknown section "%s" (known: %s)'
                                    % (where, section, ', '.join(sorted(known))))
        self.sections = collections.OrderedDict()
        for section, (attr, pattern) in SECTIONS.items():
            entries = self._entries(data, section, pattern)
            self.sections[section] = Section(attr, entries)
            setattr(self, attr, self.sections[section])
        self.lists = collections.OrderedDict(
            (k, self._list(k, v)) for k, v in self._mapping(data, 'lists').items())
        for key in REQUIRED_LISTS:
            if key not in self.lists:
                raise RegistryError('%s: lists.%s is missing' % (where, key))
        self.numbers = collections.OrderedDict(
            (k, self._number(k, v)) for k, v in self._mapping(data, 'numbers').items())
        if 'tick_queue' not in self.numbers:
            raise RegistryError('%s: numbers.tick_queue is missing' % where)
        self.mode = Modes(self._modes(data))
        self.MODES = tuple(self.mode)
        self.mode_sets = self._mode_sets(data)
        self.POINTING_MODES = self.mode_numbers('pointing')
        self.DETUMBLING_MODES = self.mode_numbers('detumbling')
        self.REQUIRED_NODES = self.names_of('required_nodes')
        self.TICK_NODES = self.names_of('tick_nodes')
        self.TOPIC_PUBLISHERS = self.names_of('topic_publishers')
        self.EVENT_TOPIC_PUBLISHERS = self.names_of('event_topic_publishers')
        self.PLANT_NAMESPACES = self.names_of('plant_namespaces')
        self.ONBOARD_NAMESPACES = self.names_of('onboard_namespaces')
        self.TICK_QUEUE = self.numbers['tick_queue'].name

    @classmethod
    def load(cls, path=REGISTRY_PATH):
        with open(path) as f:
            return cls.from_text(f.read(), path)

    @classmethod
    def from_text(cls, text, where='names.yaml'):
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise RegistryError('%s: %s' % (where, e))
        return cls(data, where)

    def names_of(self, list_key):
        """The names (or (topic, node) pairs, or strings) of a list, in its order."""
        lst = self.lists[list_key]
        if lst.kind == 'nodes':
            return tuple(self.node[k] for k in lst.items)
        if lst.kind == 'topic_nodes':
            return tuple((self.topic[t], self.node[n]) for t, n in lst.items)
        return tuple(lst.items)

    def mode_numbers(self, set_key):
        """The numbers of the modes of mode_sets.<set_key> (() if the registry has no such set)."""
        lst = self.mode_sets.get(set_key)
        return tuple(self.mode[m] for m in lst.modes) if lst else ()

    def all_names(self):
        """{name: [(section, key)]} of every node, topic, service, frame and parameter."""
        out = collections.defaultdict(list)
        for section, sec in self.sections.items():
            for key, name in sec.items():
                out[name].append((section, key))
        return dict(out)

    # ---- validation

    def _mapping(self, data, section):
        value = data.get(section)
        if not isinstance(value, dict) or not value:
            raise RegistryError('%s: %s must be a non-empty mapping' % (self.where, section))
        return value

    def _key(self, section, key):
        if not isinstance(key, str) or not _KEY.match(key):
            raise RegistryError('%s: %s.%s: a key is lower_case (a-z, 0-9, _)'
                                % (self.where, section, key))

    def _entries(self, data, section, pattern):
        entries, seen = [], {}
        for key, value in self._mapping(data, section).items():
            self._key(section, key)
            doc = None
            if isinstance(value, dict):
                extra = set(value) - {'name', 'doc'}
                if extra or 'name' not in value:
                    raise RegistryError('%s: %s.%s: an entry is a name or {name, doc} (has %s)'
                                        % (self.where, section, key, sorted(value)))
                value, doc = value['name'], value.get('doc')
            if not isinstance(value, str) or not re.fullmatch(pattern, value):
                raise RegistryError('%s: %s.%s: "%s" is not a name of the form %s'
                                    % (self.where, section, key, value, pattern))
            if value in seen:
                raise RegistryError('%s: %s.%s: "%s" is also %s.%s'
                                    % (self.where, section, key, value, section, seen[value]))
            seen[value] = key
            entries.append(Entry(key, value, doc))
        return entries

    def _list(self, key, value):
        self._key('lists', key)
        kinds = [k for k in LIST_KINDS if isinstance(value, dict) and k in value]
        if not isinstance(value, dict) or len(kinds) != 1 or set(value) - {'doc', kinds[0]}:
            raise RegistryError('%s: lists.%s: a list is {doc, one of %s}'
                                % (self.where, key, ', '.join(LIST_KINDS)))
        kind, items = kinds[0], value[kinds[0]]
        if not isinstance(items, list) or not items:
            raise RegistryError('%s: lists.%s.%s: not a non-empty list' % (self.where, key, kind))
        for item in items:
            self._list_item(key, kind, item)
        if len(set(map(str, items))) != len(items):
            raise RegistryError('%s: lists.%s: an entry repeats' % (self.where, key))
        return List(key, kind, [tuple(i) if kind == 'topic_nodes' else i for i in items],
                    value.get('doc'))

    def _list_item(self, key, kind, item):
        where = '%s: lists.%s: entry %r' % (self.where, key, item)
        if kind == 'nodes' and item not in self.node.entries:
            raise RegistryError('%s is no key of nodes' % where)
        if kind == 'topic_nodes' and not (
                isinstance(item, list) and len(item) == 2 and item[0] in self.topic.entries
                and item[1] in self.node.entries):
            raise RegistryError('%s is no [key of topics, key of nodes] pair' % where)
        if kind == 'strings' and not (isinstance(item, str) and _KEY.match(item)):
            raise RegistryError('%s is no lower_case string' % where)

    def _number(self, key, value):
        self._key('numbers', key)
        if not (isinstance(value, dict) and set(value) <= {'doc', 'value'}
                and isinstance(value.get('value'), int) and value['value'] >= 0):
            raise RegistryError('%s: numbers.%s: a number is {doc, value: a non-negative integer}'
                                % (self.where, key))
        return Entry(key, value['value'], value.get('doc'))

    def _modes(self, data):
        modes = self._mapping(data, 'modes')
        for name, number in modes.items():
            if not isinstance(name, str) or not _MODE.match(name):
                raise RegistryError('%s: modes.%s: a mode is UPPER_CASE' % (self.where, name))
            if not isinstance(number, int) or isinstance(number, bool):
                raise RegistryError('%s: modes.%s: its number is an integer' % (self.where, name))
        if sorted(modes.values()) != list(range(len(modes))):
            raise RegistryError('%s: modes: the numbers are not 0 .. %d, each once (%s)'
                                % (self.where, len(modes) - 1, sorted(modes.values())))
        return modes

    def _mode_sets(self, data):
        """mode_sets (optional): key -> {doc, modes: [mode names]}, as ModeSets."""
        sets = collections.OrderedDict()
        if 'mode_sets' not in data:
            return sets
        for key, value in self._mapping(data, 'mode_sets').items():
            self._key('mode_sets', key)
            where = '%s: mode_sets.%s' % (self.where, key)
            if not isinstance(value, dict) or set(value) - {'doc', 'modes'} or 'modes' not in value:
                raise RegistryError('%s: a mode set is {doc, modes: [mode names]}' % where)
            modes = value['modes']
            if not isinstance(modes, list) or not modes:
                raise RegistryError('%s: modes is not a non-empty list' % where)
            for m in modes:
                if m not in self.mode.numbers:
                    raise RegistryError('%s: %r is no mode of modes:' % (where, m))
            if len(set(modes)) != len(modes):
                raise RegistryError('%s: a mode repeats' % where)
            sets[key] = ModeSet(key, tuple(sorted(modes, key=self.mode.__getitem__)),
                                value.get('doc'))
        return sets
