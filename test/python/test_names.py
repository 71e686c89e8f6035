"""The launch files against include/cubesat_adcs/bridge/names.h, without a ROS master.

names.h holds every ROS name of the graph; launch/*.launch and test/integration/*.test
(roslaunch XML too) repeat some of them by hand. A wrong name there is not cosmetic: a node
accepts inputs only from the caller id of their publisher ("/" + the names.h node name,
names.h kTopicPublishers), adcs_graph refuses an unknown entry of ~nodes, and the truth
ticks only once every name of truth_dynamics/required_nodes has been announced on adcs/ready,
so a graph node started under another name, or a required node that no layout starts, drops
every message or hangs the mission.

names.h is parsed here (every `constexpr` declaration; one that is not in a known form fails
the test instead of being skipped), the launch files with xml.etree (expat for the line
numbers) and evaluated as roslaunch would: <arg> defaults and values, $(arg)/$(find)/$(env)/
$(optenv) and $(eval), if/unless, <include>, <group ns>, <node>/<test>, <remap>, <param>,
<rosparam>. $(optenv X default) always takes the default (the package's config/, whatever
ADCS_CONFIG_DIR says). Each layout of mission.launch (standalone processes, nodelets in one
manager, one_process adcs_graph; monitor and recorder on and off; rviz), the hardware-in-the-
loop split (sim.launch with fsw.launch), replay.launch, rviz.launch, config.launch and every
test/integration/*.test is evaluated; every element of every file must be instantiated by one
of them, so no branch escapes the checks. Checked:
  - names.h: plausible counts; list sizes equal their initializers; list entries declared;
    kTopicPublishers pairs each per-tick topic once with a node; kTickNodes is the truth and
    kRequiredNodes;
  - a graph node (cubesat_adcs <x>_node executable, nodelet cubesat_adcs/<X> of
    nodelet_plugins.xml, or an entry of adcs_graph's ~nodes) runs under its names.h name,
    and a node that carries a names.h node name runs that node;
  - every <remap> from/to is a names.h topic or service (to: or a listed new topic);
  - every topic-like token (sim/..., fsw/..., /sensors/gyro in rosbag's args) in any
    attribute or text is a names.h topic, service or parameter (or a config key);
  - every global parameter set by a launch file is a names.h parameter (adcs/...), a key of a
    names.h configuration namespace that exists in config/*.yaml, or a private parameter of a
    names.h node; adcs/config_dir is the directory config.launch loads; adcs/manager names
    the process that hosts the graph (nodelet manager or adcs_graph) and is unset otherwise;
    adcs/trusted_publisher is "*" or a node of the same launch;
  - truth_dynamics/required_nodes: names.h kRequiredNodes in its order, plus exactly the other
    ready-announcing nodes of that launch (monitor, recorder, the test node of a .test: its
    ready name read from the test's source); every entry is started (else the truth waits
    forever) and every started graph node is waited for; mission.launch with the monitor off
    gives kRequiredNodes itself in every layout;
  - every layout of mission.launch starts the truth and every kRequiredNodes node exactly once;
    every nodelet loads into a manager the same launch starts;
  - config.launch loads exactly the namespaces of kPlantNamespaces + kOnboardNamespaces (the
    top-level keys of config/*.yaml, one per file named after it), at the root, before the
    override file; every launch that starts a graph node loads them;
  - the frames of the rviz config that rviz.launch loads are names.h frames;
  - a wrong in-memory launch file and header are reported (so these checks cannot pass
    vacuously), and a correct one is not.

Run: /usr/bin/python3 -m unittest discover -s test/python -p test_names.py   or
     nosetests3 test/python/test_names.py
"""

import builtins
import functools
import glob
import math
import os
import re
import unittest
import xml.etree.ElementTree as ET
import xml.parsers.expat as expat

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
NAMES_H = os.path.join(ROOT, 'include', 'cubesat_adcs', 'bridge', 'names.h')
PLUGINS_XML = os.path.join(ROOT, 'nodelet_plugins.xml')
CONFIG_DIR = os.path.join(ROOT, 'config')
PACKAGE = 'cubesat_adcs'


def rel(path):
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + os.sep) else path


# ---------------------------------------------------------------------------------------------
# names.h

class HeaderError(Exception):
    """A declaration of names.h this parser does not understand (never skipped)."""


# "// ---- nodes" etc.: the section a constant is declared in says what kind of name it is.
SECTIONS = (('nodes', 'nodes'), ('topics', 'topics'), ('services', 'services'),
            ('tf frames', 'frames'), ('parameters', 'params'))

_LIT = r'"(?:[^"\\\n]|\\.)*"'
_LITS = r'%s(?:\s*%s)*' % (_LIT, _LIT)
_CHARPTR = r'(?:const\s+)?char\s*(?:const\s*)?\*\s*(?:const\s+)?'
_ITEMS = r'\{(?P<items>.*)\}'
_STRING_FORMS = [
    r'%s(?P<name>k\w+)\s*=\s*(?P<value>%s)' % (_CHARPTR, _LITS),
    r'(?:const\s+)?char\s+(?P<name>k\w+)\s*\[\s*\d*\s*\]\s*=\s*(?P<value>%s)' % _LITS,
    r'(?:std::)?string_view\s+(?P<name>k\w+)\s*=\s*(?P<value>%s)' % _LITS,
    r'auto\s+(?P<name>k\w+)\s*=\s*(?P<value>%s)(?:sv)?' % _LITS,
]
_LIST_FORMS = [
    r'std::array\s*<\s*%s,\s*(?P<size>\d+)\s*>\s*(?P<name>k\w+)\s*=\s*%s' % (_CHARPTR, _ITEMS),
    r'std::array\s*<\s*(?:std::)?string_view\s*,\s*(?P<size>\d+)\s*>\s*(?P<name>k\w+)\s*=\s*%s'
    % _ITEMS,
    r'%s(?P<name>k\w+)\s*\[\s*(?P<size>\d*)\s*\]\s*=\s*%s' % (_CHARPTR, _ITEMS),
    r'std::initializer_list\s*<\s*%s>\s*(?P<name>k\w+)\s*=\s*%s' % (_CHARPTR, _ITEMS),
]
# std::array<std::pair<const char*, const char*>, N> kX = {{{kA, kB}, ...}}
_PAIRS_FORM = (r'std::array\s*<\s*std::pair\s*<\s*%s,\s*%s>\s*,\s*(?P<size>\d+)\s*>\s*'
               r'(?P<name>k\w+)\s*=\s*\{\s*\{(?P<items>.*)\}\s*\}' % (_CHARPTR, _CHARPTR))
_NUMBER_FORM = (r'(?:(?:unsigned|signed)\s+)?(?:int|long|short|double|float|bool|unsigned|'
                r'(?:std::)?u?int\d+_t|(?:std::)?size_t)\s+(?P<name>k\w+)\s*=\s*'
                r'(?P<value>[-+]?[\d.]+(?:[eE][-+]?\d+)?[uUlLfF]*|true|false)')


def _blank_comments(text):
    """text with every comment replaced by blanks (newlines kept: offsets keep their line)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            if j < 0:
                raise HeaderError('unterminated /* comment')
            out.append(re.sub(r'[^\n]', ' ', text[i:j + 2]))
            i = j + 2
        else:
            out.append(c)
            i += 1
    return ''.join(out)


def _split_items(s, where):
    """The entries of a brace initializer (string literals or identifiers)."""
    items, pos, s = [], 0, s.strip()
    item = re.compile(r'\s*(%s|[^,"]+?)\s*(?:,|$)' % _LITS)
    while pos < len(s):
        m = item.match(s, pos)
        if not m:
            raise HeaderError('%s: cannot split the initializer {%s}' % (where, s))
        items.append(m.group(1))
        pos = m.end()
    return items


def _literal(s, where):
    value = ''
    for lit in re.findall(_LIT, s):
        body = lit[1:-1]
        bad = re.search(r'\\[^\\"]', body)
        if bad:
            raise HeaderError('%s: escape %s in a name' % (where, bad.group(0)))
        value += re.sub(r'\\(.)', r'\1', body)
    return value


class Names(object):
    """The constants of names.h: strings and string lists by section, and numbers."""

    def __init__(self, text, path=NAMES_H, require=True):
        self.path = path
        self.strings = {}   # kX -> (value, section, line)
        self.lists = {}     # kX -> ([values], section, line)
        self.numbers = {}   # kX -> text of the value
        self.pairs = {}     # kX -> ([(value, value)], section, line)
        headers = [(text.count('\n', 0, m.start()) + 1, m.group(1).strip().lower())
                   for m in re.finditer(r'^[ \t]*//[ \t]*-{3,}[ \t]*(.+?)[ \t]*$', text, re.M)]
        code = _blank_comments(text)
        if re.search(r'^\s*#\s*define\s+\w+\s+"', code, re.M):
            raise HeaderError('%s: a name defined by a macro: declare it constexpr' % rel(path))
        spans = []
        for m in re.finditer(r'\bconstexpr\b', code):
            start = max(code.rfind(c, 0, m.start()) for c in ';{}') + 1
            end, depth = m.end(), 0
            while end < len(code) and not (code[end] == ';' and depth == 0):
                depth += {'{': 1, '}': -1}.get(code[end], 0)
                end += 1
            if end == len(code):
                raise HeaderError('%s: constexpr without ";"' % rel(path))
            spans.append((start, end))
            self._declaration(code, start, end, headers)
        for m in re.finditer(r'\b(k[A-Z]\w*)\s*(?:\[[^\]]*\])?\s*=[^=]', code):
            if not any(s <= m.start() < e for s, e in spans):
                raise HeaderError('%s:%d: %s is not declared in a supported constexpr form' % (
                    rel(path), code.count('\n', 0, m.start()) + 1, m.group(1)))
        relied_on = ('kRequiredNodes', 'kPlantNamespaces', 'kOnboardNamespaces', 'kTruthDynamics',
                     'kMissionMonitor', 'kMissionRecorder', 'kReady', 'kConfigDirParam',
                     'kManagerParam', 'kTrustedPublisherParam')
        for k in relied_on if require else ():
            if k not in self.strings and k not in self.lists:
                raise HeaderError('%s: no %s (this test relies on it)' % (rel(path), k))

    def _declaration(self, code, start, end, headers):
        stmt = ' '.join(code[start:end].split())
        line = code.count('\n', 0, start + len(code[start:end]) - len(code[start:end].lstrip()))
        line += 1
        where = '%s:%d' % (rel(self.path), line)
        decl = re.sub(r'^(?:(?:inline|static|constexpr)\s+)+', '', stmt)
        before = [title for l, title in headers if l < line]
        if not before:
            raise HeaderError('%s: constant before any "// ---- <section>" line' % where)
        section = next((kind for title, kind in SECTIONS if before[-1].startswith(title)), None)
        if section is None:
            raise HeaderError('%s: unknown section "%s"' % (where, before[-1]))
        for form in _STRING_FORMS:
            m = re.fullmatch(form, decl)
            if m:
                self._add(self.strings, m.group('name'), _literal(m.group('value'), where),
                          section, line, where)
                return
        for form in _LIST_FORMS:
            m = re.fullmatch(form, decl, re.S)
            if m:
                values = self._entries(m.group('items'), m.group('name'), where)
                self._check_size(m, len(values), where)
                self._add(self.lists, m.group('name'), values, section, line, where)
                return
        m = re.fullmatch(_PAIRS_FORM, decl, re.S)
        if m:
            rest = re.sub(r'\{([^{}]*)\}', '', m.group('items'))
            if rest.strip(' ,'):
                raise HeaderError('%s: %s: cannot read "%s" between the pairs' % (
                    where, m.group('name'), rest.strip()))
            pairs = [tuple(self._entries(p, m.group('name'), where))
                     for p in re.findall(r'\{([^{}]*)\}', m.group('items'))]
            for p in pairs:
                if len(p) != 2:
                    raise HeaderError('%s: %s: a pair of %d entries' % (
                        where, m.group('name'), len(p)))
            self._check_size(m, len(pairs), where)
            self._add(self.pairs, m.group('name'), pairs, section, line, where)
            return
        m = re.fullmatch(_NUMBER_FORM, decl)
        if m:
            self.numbers[m.group('name')] = m.group('value')
            return
        raise HeaderError('%s: cannot parse the declaration "%s"' % (where, stmt))

    def _entries(self, items, name, where):
        """The values of an initializer's entries: string literals or declared constants."""
        values = []
        for item in _split_items(items, where):
            if re.fullmatch(_LITS, item):
                values.append(_literal(item, where))
            elif re.fullmatch(r'(?:(?:adcs::)?names::)?(k\w+)', item):
                ref = item.split('::')[-1]
                if ref not in self.strings:
                    raise HeaderError('%s: %s refers to %s, no string constant declared '
                                      'before it' % (where, name, ref))
                values.append(self.strings[ref][0])
            else:
                raise HeaderError('%s: %s: cannot read the entry "%s"' % (where, name, item))
        return values

    @staticmethod
    def _check_size(m, count, where):
        size = m.groupdict().get('size')
        if size and int(size) != count:
            raise HeaderError('%s: %s has size %s but %d initializers (the rest would be '
                              'null pointers)' % (where, m.group('name'), size, count))

    def _add(self, table, name, value, section, line, where):
        if any(name in t for t in (self.strings, self.lists, self.numbers, self.pairs)):
            raise HeaderError('%s: %s declared twice' % (where, name))
        table[name] = (value, section, line)

    def of(self, section):
        """{kX: value} of the string constants of one section."""
        return {k: v for k, (v, s, _) in self.strings.items() if s == section}

    def const(self, section, value):
        """'kX = "value"' of the constant of that section with this value (or '-')."""
        for k, v in sorted(self.of(section).items()):
            if v == value or v.lstrip('/') == value.lstrip('/'):
                return 'names.h %s = "%s"' % (k, v)
        return '-'

    def list(self, name):
        return list(self.lists[name][0])

    @property
    def nodes(self):
        return set(self.of('nodes').values())

    @property
    def topics(self):
        """Topics without the leading '/' (names.h's are relative, but for /clock)."""
        return {v.lstrip('/') for v in self.of('topics').values()}

    @property
    def services(self):
        return {v.lstrip('/') for v in self.of('services').values()}

    @property
    def params(self):
        return {'/' + v.lstrip('/') for v in self.of('params').values()}

    @property
    def namespaces(self):
        return set(self.list('kPlantNamespaces')) | set(self.list('kOnboardNamespaces'))

    def frame(self, name):
        frames = self.of('frames')
        if name in frames.values():
            return True
        return any(k.endswith('Prefix') and re.fullmatch(re.escape(v) + r'\d+', name)
                   for k, v in frames.items())

    def s(self, name):
        return self.strings[name][0]


@functools.lru_cache(maxsize=None)
def names():
    with open(NAMES_H) as f:
        return Names(f.read())


@functools.lru_cache(maxsize=None)
def nominal_config():
    """{namespace: tree} of config/*.yaml (for "does this key exist")."""
    out = {}
    for path in sorted(glob.glob(os.path.join(CONFIG_DIR, '*.yaml'))):
        with open(path) as f:
            out.update(yaml.safe_load(f) or {})
    return out


def config_has(parts):
    node = nominal_config()
    for p in parts:
        if not isinstance(node, dict) or p not in node:
            return False
        node = node[p]
    return True


@functools.lru_cache(maxsize=None)
def nodelet_classes():
    return {c.get('name') for c in ET.parse(PLUGINS_XML).getroot().iter('class')}


# ---------------------------------------------------------------------------------------------
# roslaunch XML

class LaunchError(Exception):
    """A launch file this model (or roslaunch) cannot evaluate."""


class _Element(ET.Element):
    """An element that remembers its file and line (.file, .line)."""


def parse_xml(path, text=None):
    if text is None:
        with open(path, 'rb') as f:
            text = f.read()
    builder = ET.TreeBuilder(element_factory=_Element)
    parser = expat.ParserCreate()

    def start(tag, attrs):
        el = builder.start(tag, attrs)
        el.file, el.line = path, parser.CurrentLineNumber
    parser.StartElementHandler = start
    parser.EndElementHandler = builder.end
    parser.CharacterDataHandler = builder.data
    try:
        parser.Parse(text, True)
    except expat.ExpatError as e:
        raise LaunchError('%s: %s' % (rel(path), e))
    return builder.close()


def where(el):
    key = next((k for k in ('name', 'test-name', 'param', 'from', 'file') if k in el.attrib),
               None)
    return '%s:%d <%s%s>' % (rel(el.file), el.line, el.tag,
                             ' %s="%s"' % (key, el.get(key)) if key else '')


def convert_auto(value):
    """roslaunch.loader.convert_value(value, 'auto')."""
    try:
        if '.' in value:
            return float(value)
        if '_' not in value:
            return int(value)
    except ValueError:
        pass
    if value.lower() in ('true', 'false'):
        return value.lower() == 'true'
    return value


def truth(value, el):
    v = value.lower()
    if v in ('1', 'true'):
        return True
    if v in ('0', 'false'):
        return False
    raise LaunchError('%s: "%s" is neither true nor false' % (where(el), value))


class _EvalScope(object):
    """roslaunch's _DictWrapper: the arguments by name (auto-converted), then the functions."""

    def __init__(self, args, functions):
        self.args, self.functions = args, functions

    def __getitem__(self, key):
        if key in self.functions:
            return self.functions[key]
        return convert_auto(self.args[key])


_SUBST = re.compile(r'\$\((\w+)((?:\s+[^()\s]+)*)\s*\)')
_EVAL_BUILTINS = {k: getattr(builtins, k) for k in ('list', 'dict', 'map', 'str', 'float', 'int')}


def _find(pkg, el):
    if pkg != PACKAGE:
        raise LaunchError('%s: $(find %s): only %s is modelled' % (where(el), pkg, PACKAGE))
    return ROOT


def resolve(s, args, el):
    """s with its substitution args resolved as roslaunch does (None stays None)."""
    if s is None:
        return None

    def arg(name):
        if name not in args:
            raise LaunchError('%s: $(arg %s) is not declared (before this use)' % (where(el), name))
        return args[name]
    if s.startswith('$(eval ') and s.endswith(')'):
        expr = s[len('$(eval '):-1]
        if '__' in expr:
            raise LaunchError('%s: $(eval) with "__"' % where(el))
        functions = {k: v for k, v in math.__dict__.items() if not k.startswith('_')}
        functions.update({
            'true': True, 'false': False, 'True': True, 'False': False,
            'arg': lambda n: convert_auto(arg(n)),
            'env': lambda n: '/ENV/' + n,
            'optenv': lambda n, default='': default,
            'find': lambda p: _find(p, el),
            'anon': lambda n: n,
            'dirname': lambda: os.path.dirname(el.file)})
        try:
            return str(eval(expr, {'__builtins__': _EVAL_BUILTINS}, _EvalScope(args, functions)))
        except LaunchError:
            raise
        except Exception as e:
            raise LaunchError('%s: $(eval %s): %s: %s' % (where(el), expr, type(e).__name__, e))

    def sub(m):
        kind, words = m.group(1), m.group(2).split()
        if kind == 'arg' and len(words) == 1:
            return arg(words[0])
        if kind == 'find' and len(words) == 1:
            return _find(words[0], el)
        if kind == 'env' and len(words) == 1:
            return '/ENV/' + words[0]
        if kind == 'optenv' and words:
            return ' '.join(words[1:])
        if kind == 'anon' and len(words) == 1:
            return words[0]
        if kind == 'dirname' and not words:
            return os.path.dirname(el.file)
        raise LaunchError('%s: cannot resolve %s' % (where(el), m.group(0)))
    return _SUBST.sub(sub, s)


def ns_join(ns, name):
    full = name if name.startswith('/') else ns.rstrip('/') + '/' + name
    return '/' + '/'.join(p for p in full.split('/') if p)


class Node(object):
    def __init__(self, el, name, full, pkg, type_, args, remaps, test_name=None):
        self.el, self.name, self.full, self.pkg, self.type = el, name, full, pkg, type_
        self.args, self.remaps, self.test_name = args, remaps, test_name
        self.params = {}

    def kind(self):
        """(kind, names.h node it runs or None, nodelet manager it loads into or None)."""
        words = self.args.split()
        if self.test_name is not None:
            return 'test', None, None
        if self.pkg == PACKAGE and self.type.endswith('_node'):
            return 'process', self.type[:-len('_node')], None
        if self.pkg == PACKAGE and self.type == 'adcs_graph':
            return 'graph', None, None
        if self.pkg == 'nodelet' and self.type == 'nodelet' and words[:1] == ['manager']:
            return 'manager', None, None
        if self.pkg == 'nodelet' and self.type == 'nodelet' and words[:1] == ['load']:
            if len(words) != 3:
                raise LaunchError('%s: nodelet args "load CLASS MANAGER" expected' % where(self.el))
            cls = words[1].split('/')[-1]
            return 'nodelet', re.sub(r'(?<!^)(?=[A-Z])', '_', cls).lower(), words[2]
        return 'other', None, None


class Param(object):
    def __init__(self, value, el, node, via=()):
        self.value, self.el, self.node = value, el, node
        self.via = list(via)  # where a value "$(arg x)" came from: include args, arg default

    def where(self):
        return where(self.el) + ''.join(' <- ' + where(e) for e in self.via)


class Graph(object):
    """What one roslaunch invocation (or several on one master) puts on the master."""

    def __init__(self, label):
        self.label = label
        self.nodes = []       # Node, tests included
        self.params = {}      # full name -> Param
        self.loads = []       # (namespace, file, element) of <rosparam command="load" file=...>
        self.remaps = []      # (from, to, element)
        self.visited = set()  # (file, line, tag) of every element instantiated
        self.files = set()

    def graph_nodes(self):
        """[(names.h node, how, Node)] of the graph nodes this launch starts or hosts."""
        out = []
        for n in self.nodes:
            kind, node, _ = n.kind()
            if kind in ('process', 'nodelet') and n.name == node:
                out.append((node, kind, n))
            elif kind == 'graph':
                hosted = n.params.get(n.full + '/nodes')
                for h in (hosted.value if hosted and isinstance(hosted.value, list) else []):
                    out.append((h, 'hosted in ' + n.full, n))
        return out

    def started(self):
        return {node for node, _, _ in self.graph_nodes()}


class Walker(object):
    def __init__(self, graph, sources=None):
        self.graph, self.sources = graph, sources or {}

    def launch(self, path, passed, ns='/', origins=None):
        root = _parsed(path, self.sources.get(path))
        if root.tag != 'launch':
            raise LaunchError('%s: root element <%s>, not <launch>' % (rel(path), root.tag))
        self.graph.files.add(path)
        ctx = {'args': {}, 'passed': dict(passed), 'used': set(), 'origins': {},
               'passed_origins': origins or {}}
        self._children(root, ctx, ns, [])
        unused = set(passed) - ctx['used']
        if unused:
            raise LaunchError('%s: arguments %s given but not declared' % (rel(path),
                                                                           sorted(unused)))

    def _enabled(self, el, ctx):
        for attr, want in (('if', True), ('unless', False)):
            if attr in el.attrib and truth(resolve(el.get(attr), ctx['args'], el), el) != want:
                return False
        return True

    def _r(self, el, attr, ctx, required=False):
        if required and attr not in el.attrib:
            raise LaunchError('%s: no %s attribute' % (where(el), attr))
        return resolve(el.get(attr), ctx['args'], el)

    def _children(self, parent, ctx, ns, remaps):
        for el in parent:
            if not self._enabled(el, ctx):
                continue
            self.graph.visited.add((el.file, el.line, el.tag))
            if el.tag == 'arg':
                self._arg(el, ctx)
            elif el.tag == 'group':
                gns = ns_join(ns, self._r(el, 'ns', ctx)) if 'ns' in el.attrib else ns
                self._children(el, ctx, gns, list(remaps))
            elif el.tag == 'include':
                self._include(el, ctx, ns)
            elif el.tag in ('node', 'test'):
                self._node(el, ctx, ns, remaps)
            elif el.tag == 'param':
                self._param(el, ctx, ns, None)
            elif el.tag == 'rosparam':
                self._rosparam(el, ctx, ns, None)
            elif el.tag == 'remap':
                remaps.append(self._remap(el, ctx))
            elif el.tag not in ('env', 'machine'):
                raise LaunchError('%s: element not modelled by this test' % where(el))

    def _arg(self, el, ctx):
        name = self._r(el, 'name', ctx, True)
        if name in ctx['args']:
            raise LaunchError('%s: argument declared twice' % where(el))
        if 'value' in el.attrib:
            if name in ctx['passed']:
                raise LaunchError('%s: fixed value, cannot be passed' % where(el))
            value = self._r(el, 'value', ctx)
            ctx['origins'][name] = [el]
        elif name in ctx['passed']:
            value = ctx['passed'][name]
            ctx['used'].add(name)
            ctx['origins'][name] = ctx['passed_origins'].get(name, [])
        elif 'default' in el.attrib:
            value = self._r(el, 'default', ctx)
            ctx['origins'][name] = [el]
        else:
            raise LaunchError('%s: required argument not given' % where(el))
        ctx['args'][name] = value

    @staticmethod
    def _via(raw, ctx):
        m = re.fullmatch(r'\$\(arg\s+(\w+)\s*\)', raw or '')
        return ctx['origins'].get(m.group(1), []) if m else []

    def _include(self, el, ctx, ns):
        if truth(el.get('pass_all_args', 'false'), el):
            raise LaunchError('%s: pass_all_args is not modelled' % where(el))
        child, origins = {}, {}
        for c in el:
            if c.tag not in ('arg', 'env'):
                raise LaunchError('%s: not modelled inside <include>' % where(c))
            if self._enabled(c, ctx):
                self.graph.visited.add((c.file, c.line, c.tag))
                if c.tag == 'arg':
                    name = self._r(c, 'name', ctx, True)
                    child[name] = self._r(c, 'value', ctx, True)
                    origins[name] = [c] + self._via(c.get('value'), ctx)
        ins = ns_join(ns, self._r(el, 'ns', ctx)) if 'ns' in el.attrib else ns
        self.launch(self._r(el, 'file', ctx, True), child, ins, origins)

    def _node(self, el, ctx, ns, remaps):
        test_name = self._r(el, 'test-name', ctx, True) if el.tag == 'test' else None
        name = self._r(el, 'name', ctx, test_name is None) or test_name
        nns = ns_join(ns, self._r(el, 'ns', ctx)) if 'ns' in el.attrib else ns
        node = Node(el, name, ns_join(nns, name), self._r(el, 'pkg', ctx, True),
                    self._r(el, 'type', ctx, True), self._r(el, 'args', ctx) or '', list(remaps),
                    test_name)
        for c in el:
            if not self._enabled(c, ctx):
                continue
            self.graph.visited.add((c.file, c.line, c.tag))
            if c.tag == 'remap':
                node.remaps.append(self._remap(c, ctx))
            elif c.tag == 'param':
                self._param(c, ctx, node.full, node)
            elif c.tag == 'rosparam':
                self._rosparam(c, ctx, node.full, node)
            elif c.tag != 'env':
                raise LaunchError('%s: not modelled inside <%s>' % (where(c), el.tag))
        self.graph.nodes.append(node)

    def _remap(self, el, ctx):
        r = (self._r(el, 'from', ctx, True), self._r(el, 'to', ctx, True), el)
        self.graph.remaps.append(r)
        return r

    def _set(self, full, value, el, node, via=()):
        param = Param(value, el, node, via)
        self.graph.params[full] = param
        if node is not None:
            node.params[full] = param

    def _param(self, el, ctx, ns, node):
        name = self._r(el, 'name', ctx, True)
        if name.startswith('~'):
            raise LaunchError('%s: private "~" names are not modelled' % where(el))
        full = ns_join(ns, name)
        if 'value' in el.attrib:
            raw, type_ = self._r(el, 'value', ctx), (el.get('type') or 'auto').lower()
            try:
                value = {'auto': convert_auto, 'str': str, 'string': str, 'int': int,
                         'double': float, 'bool': lambda v: truth(v, el),
                         'yaml': yaml.safe_load}[type_](raw)
            except (KeyError, ValueError) as e:
                raise LaunchError('%s: value "%s" of type %s: %s' % (where(el), raw, type_, e))
        else:
            kind = next((k for k in ('command', 'textfile', 'binfile') if k in el.attrib), None)
            if kind is None:
                raise LaunchError('%s: <param> without value' % where(el))
            value = '<%s %s>' % (kind, self._r(el, kind, ctx))
        self._set(full, value, el, node, self._via(el.get('value'), ctx))

    def _rosparam(self, el, ctx, ns, node):
        command = el.get('command', 'load')
        rns = ns_join(ns, self._r(el, 'ns', ctx)) if 'ns' in el.attrib else ns
        param = self._r(el, 'param', ctx)
        full = ns_join(rns, param) if param else rns
        if command in ('dump', 'delete'):
            return
        if command != 'load':
            raise LaunchError('%s: command="%s"' % (where(el), command))
        if 'file' in el.attrib:
            self.graph.loads.append((full, self._r(el, 'file', ctx), el))
            return
        text = el.text or ''
        if truth(el.get('subst_value', 'false'), el):
            text = resolve(text, ctx['args'], el)
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise LaunchError('%s: YAML: %s' % (where(el), e))
        if param is None and not isinstance(value, dict):
            raise LaunchError('%s: <rosparam> text without param= must be a dictionary'
                              % where(el))
        self._set(full, value, el, node, self._via(el.text, ctx))


_PARSED = {}


def _parsed(path, text=None):
    if text is not None:
        return parse_xml(path, text)
    if path not in _PARSED:
        if not os.path.isfile(path):
            raise LaunchError('no such launch file: %s' % rel(path))
        _PARSED[path] = parse_xml(path)
    return _PARSED[path]


def evaluate(label, runs, sources=None):
    """Graph of the launch files `runs` ([(path, {arg: value})]) started on one master."""
    graph = Graph(label)
    walker = Walker(graph, sources)
    for path, args in runs:
        walker.launch(path, args)
    return graph


def launch_path(name):
    return os.path.join(ROOT, 'launch', name)


def launch_files():
    return sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch')) +
                  glob.glob(os.path.join(ROOT, 'test', 'integration', '*.test')))


MISSION_LAYOUTS = (('standalone', {}), ('in_process', {'in_process': 'true'}),
                   ('one_process', {'one_process': 'true'}))


def mission_args(layout, monitor, record, **more):
    args = dict(dict(MISSION_LAYOUTS)[layout], monitor=monitor, record=record, **more)
    return 'mission.launch %s monitor:=%s record:=%s%s' % (
        layout, monitor, record, ''.join(' %s:=%s' % kv for kv in sorted(more.items()))), args


def evaluation_plan():
    plan = []
    for layout, _ in MISSION_LAYOUTS:
        for monitor in ('true', 'false'):
            for record in ('false', 'true'):
                label, args = mission_args(layout, monitor, record)
                plan.append((label, [(launch_path('mission.launch'), args)]))
    label, args = mission_args('standalone', 'true', 'false', rviz='true', respawn='true')
    plan.append((label, [(launch_path('mission.launch'), args)]))
    for monitor in ('true', 'false'):
        plan.append(('hardware in the loop: sim.launch monitor:=%s + fsw.launch' % monitor,
                     [(launch_path('sim.launch'), {'monitor': monitor}),
                      (launch_path('fsw.launch'), {})]))
    plan.append(('replay.launch', [(launch_path('replay.launch'), {'bag': '/tmp/mission.bag'})]))
    plan.append(('rviz.launch', [(launch_path('rviz.launch'), {})]))
    plan.append(('config.launch', [(launch_path('config.launch'), {})]))
    plan.append(('config.launch with overrides and estimator',
                 [(launch_path('config.launch'),
                   {'overrides': '/tmp/overrides.yaml', 'estimator': 'wahba'})]))
    for path in sorted(glob.glob(os.path.join(ROOT, 'test', 'integration', '*.test'))):
        plan.append((rel(path), [(path, {})]))
    return plan


@functools.lru_cache(maxsize=None)
def graphs():
    return tuple(evaluate(label, runs) for label, runs in evaluation_plan())


# ---------------------------------------------------------------------------------------------
# Checks: each returns a list of problems (strings naming file:line, element and constant).

# Graph executables deliberately run under another name.
NODE_NAME_EXCEPTIONS = {
    ('launch/replay.launch', 'replay_estimator'):
        'a fresh estimator re-estimating a bag next to the recorded /estimator; its inputs come '
        'from /player (adcs/trusted_publisher)',
}
# Remap targets that are new topics, not names.h ones.
REMAP_TARGETS = {
    'replay/attitude': 'replay.launch: the re-estimated attitude, next to the recorded '
                       'fsw/attitude (README "Replay", test_replay.py)',
}
# ready names of the <test> executables: GraphObserver("x"), String(data="x"),
# ReadyAnnouncer>(nh, "x", ...).
READY_PATTERNS = (r'GraphObserver\(\s*"([^"]+)"', r'String\(\s*data\s*=\s*"([^"]+)"\s*\)',
                  r'ReadyAnnouncer>?\s*\(\s*[\w:]+\s*,\s*"([^"]+)"')
# truth_dynamics' private parameter of the nodes it waits for (truth_dynamics_node.cpp).
REQUIRED_NODES_PARAM = 'required_nodes'


def check_node_names(graph, n):
    problems = []
    for node in graph.nodes:
        kind, exe, _ = node.kind()
        w = where(node.el)
        if kind == 'nodelet' and node.args.split()[1] not in nodelet_classes():
            problems.append('%s: nodelet class %s is not in nodelet_plugins.xml' % (
                w, node.args.split()[1]))
        if exe is not None:
            if exe not in n.nodes:
                problems.append('%s: %s/%s runs "%s", no node of names.h (nodes: %s)' % (
                    w, node.pkg, node.type if kind == 'process' else node.args, exe,
                    sorted(n.nodes)))
            elif node.name != exe and (rel(node.el.file), node.name) not in NODE_NAME_EXCEPTIONS:
                problems.append('%s: runs the %s node under the name "%s"; %s' % (
                    w, exe, node.name, n.const('nodes', exe)))
        elif node.name in n.nodes and kind != 'test':
            problems.append('%s: named like %s but runs %s/%s %s, not that node' % (
                w, n.const('nodes', node.name), node.pkg, node.type, node.args))
        if kind == 'graph':
            hosted = node.params.get(node.full + '/nodes')
            if hosted is None or not isinstance(hosted.value, list):
                problems.append('%s: adcs_graph without a ~nodes list' % w)
                continue
            for h in hosted.value:
                if h not in n.nodes:
                    problems.append('%s: ~nodes entry "%s" is no names.h node (nodes: %s)' % (
                        where(hosted.el), h, sorted(n.nodes)))
    seen = {}
    for node, how, obj in graph.graph_nodes():
        if node in seen:
            problems.append('%s: %s node started twice (%s and %s, at %s)' % (
                graph.label, node, seen[node][0], how, where(obj.el)))
        seen[node] = (how, obj)
    return problems


def check_remaps(graph, n):
    problems = []
    known = n.topics | n.services
    for frm, to, el in graph.remaps:
        if frm.lstrip('/') not in known:
            problems.append('%s: remap from "%s": not a names.h topic or service' % (where(el),
                                                                                     frm))
        if to.lstrip('/') not in known and to.lstrip('/') not in REMAP_TARGETS:
            problems.append('%s: remap to "%s": not a names.h topic or service (nor one of the '
                            'listed new topics %s)' % (where(el), to, sorted(REMAP_TARGETS)))
    return problems


def topic_prefixes(n):
    return {t.split('/')[0] for t in n.topics | n.services if '/' in t}


def check_topic_tokens(root, n):
    """Topic-like tokens (fsw/attitude, /sensors/gyro) in every attribute and text of a file."""
    problems, prefixes = [], topic_prefixes(n)
    known = n.topics | n.services | {p.lstrip('/') for p in n.params}
    for el in root.iter():
        for attr, value in list(el.attrib.items()) + [('text', el.text or '')]:
            for token in re.split(r'[\s,\[\]()\'"=:;{}$]+', value):
                m = re.fullmatch(r'/?([A-Za-z_]\w*)((?:/[A-Za-z_]\w*)+)', token)
                if not m or m.group(1) not in prefixes:
                    continue
                if token.lstrip('/') in known or config_has(token.strip('/').split('/')):
                    continue
                problems.append('%s %s: "%s" looks like a topic of the graph but is no names.h '
                                'topic, service or parameter' % (where(el), attr, token))
    return problems


def check_params(graph, n):
    problems = []
    managers = {node.full for node in graph.nodes if node.kind()[0] in ('manager', 'graph')}
    node_names = {node.full for node in graph.nodes}
    hosts = {node.full for node in graph.nodes if node.kind()[0] == 'graph' or
             node.kind()[0] == 'manager' and any(o.kind()[0] == 'nodelet' for o in graph.nodes)}
    config_dirs = {os.path.dirname(f) for ns, f, el in graph.loads
                   if os.path.splitext(os.path.basename(f))[0] in n.namespaces}
    for full, p in sorted(graph.params.items()):
        if p.node is not None:
            continue  # a node's own parameter (inside its <node>)
        w, parts = p.where(), full.strip('/').split('/')
        if full == '/use_sim_time':
            continue
        if parts[0] == 'adcs':
            if full not in n.params:
                problems.append('%s: %s is not a names.h parameter (%s)' % (
                    w, full, ', '.join('%s = "%s"' % kv for kv in sorted(n.of('params').items()))))
        elif parts[0] in n.namespaces:
            if not config_has(parts):
                problems.append('%s: %s: config/%s.yaml has no such key (a names.h '
                                'configuration namespace; a typo is read by no node)' % (
                                    w, full, parts[0]))
        elif parts[0] in ('plant', 'onboard'):
            side = n.list('kPlantNamespaces' if parts[0] == 'plant' else 'kOnboardNamespaces')
            if len(parts) < 2 or parts[1] not in side or not config_has(parts[1:]):
                problems.append('%s: %s: not a key of the %s side\'s namespaces %s' % (
                    w, full, parts[0], side))
        elif parts[0] not in n.nodes:
            problems.append('%s: %s: its namespace "%s" is no names.h configuration namespace, '
                            'node or parameter' % (w, full, parts[0]))
    for const, check in (('kConfigDirParam', 'dir'), ('kManagerParam', 'manager'),
                         ('kTrustedPublisherParam', 'publisher')):
        full = '/' + n.s(const).lstrip('/')
        p = graph.params.get(full)
        if check == 'manager' and hosts and p is None:
            problems.append('%s: the graph runs in %s but %s (names.h %s) is not set' % (
                graph.label, sorted(hosts), full, const))
        if p is None:
            continue
        value, w = str(p.value), p.where()
        if check == 'dir' and config_dirs and {value} != config_dirs:
            problems.append('%s: %s = "%s", but the configuration is loaded from %s' % (
                w, full, value, sorted(config_dirs)))
        if check == 'manager' and ns_join('/', value) not in (hosts or managers):
            problems.append('%s: %s = "%s" (names.h %s) is not the process hosting the graph '
                            'in this launch (%s)' % (w, full, value, const, sorted(hosts) or
                                                     'none: standalone processes'))
        if check == 'publisher' and value != '*' and ns_join('/', value) not in node_names:
            problems.append('%s: %s = "%s" (names.h %s) is no node of this launch' % (
                w, full, value, const))
    for node in graph.nodes:
        kind, _, manager = node.kind()
        if kind == 'nodelet' and ns_join(node.full.rsplit('/', 1)[0] or '/', manager) \
                not in managers:
            problems.append('%s: loads into manager "%s", which this launch (%s) does not '
                            'start' % (where(node.el), manager, graph.label))
    return problems


def executable_source(node):
    for candidate in (node.type, node.type + '.cpp', node.type + '.py'):
        path = os.path.join(ROOT, 'test', 'integration', candidate)
        if os.path.isfile(path):
            return path
    raise LaunchError('%s: no source of test executable %s in test/integration' % (
        where(node.el), node.type))


@functools.lru_cache(maxsize=None)
def ready_names(path):
    """The names a test executable announces on adcs/ready (literal strings in its source)."""
    with open(path) as f:
        text = f.read()
    return frozenset(m for p in READY_PATTERNS for m in re.findall(p, text))


def check_required_nodes(graph, n):
    truth_node = n.s('kTruthDynamics')
    started = graph.started()
    if truth_node not in started:
        return []
    announced = {}
    for node in graph.nodes:
        if node.kind()[0] == 'test':
            path = executable_source(node)
            for name in ready_names(path):
                announced[name] = '%s (%s)' % (where(node.el), rel(path))
    full = '/%s/%s' % (truth_node, REQUIRED_NODES_PARAM)
    p = graph.params.get(full)
    if p is None:
        return ['%s: %s is not set (the truth would wait for names.h kRequiredNodes, fine, but '
                'the launch files always set it)' % (graph.label, full)]
    w, value = p.where(), p.value
    if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
        return ['%s: %s = %r is not a list of node names' % (w, full, value)]
    problems, required = [], n.list('kRequiredNodes')
    at = '%s (evaluated for %s)' % (w, graph.label)
    if value[:len(required)] != required:
        problems.append('%s: %s = %s does not start with names.h kRequiredNodes = %s' % (
            at, full, value, required))
    if len(set(value)) != len(value):
        problems.append('%s: %s = %s repeats a node' % (at, full, value))
    for v in value:
        if v not in started and v not in announced:
            problems.append('%s: %s lists "%s", but no node of this launch announces it: the truth '
                            'would wait forever' % (at, full, v))
    for node in sorted(started - {truth_node} - set(value)):
        problems.append('%s: %s = %s lacks "%s", which this launch starts (%s): the truth may '
                        'tick before it is connected' % (at, full, value, node,
                                                         n.const('nodes', node)))
    for name, src in sorted(announced.items()):
        if name not in value:
            problems.append('%s: %s = %s lacks "%s", the ready name of %s' % (
                at, full, value, name, src))
    return problems


def check_config_namespaces(graph, n):
    """config.launch's loads of config/*.yaml against kPlantNamespaces + kOnboardNamespaces."""
    problems, loaded = [], {}
    config_loads = [(ns, f, el) for ns, f, el in graph.loads
                    if os.path.dirname(f) == CONFIG_DIR]
    for ns, f, el in config_loads:
        if ns != '/':
            problems.append('%s: loads %s into %s; the nodes read the namespaces at the root' % (
                where(el), rel(f), ns))
        if not os.path.isfile(f):
            problems.append('%s: no such file %s' % (where(el), rel(f)))
            continue
        with open(f) as fh:
            keys = list((yaml.safe_load(fh) or {}).keys())
        stem = os.path.splitext(os.path.basename(f))[0]
        if keys != [stem]:
            problems.append('%s: %s holds the namespaces %s, expected just "%s"' % (
                where(el), rel(f), keys, stem))
        for k in keys:
            if k in loaded:
                problems.append('%s: namespace %s loaded twice (also %s)' % (where(el), k,
                                                                             loaded[k]))
            loaded[k] = where(el)
    sides = {'kPlantNamespaces': n.list('kPlantNamespaces'),
             'kOnboardNamespaces': n.list('kOnboardNamespaces')}
    for const, side in sorted(sides.items()):
        for ns in side:
            if ns not in loaded:
                problems.append('%s: names.h %s lists "%s", which no configuration file of %s '
                                'loads' % (graph.label, const, ns, rel(CONFIG_DIR)))
    for ns in sorted(set(loaded) - n.namespaces):
        problems.append('%s: namespace "%s" is loaded but in neither names.h kPlantNamespaces '
                        'nor kOnboardNamespaces: no node reads it' % (loaded[ns], ns))
    last_config = max((graph.loads.index(x) for x in config_loads), default=-1)
    for i, (ns, f, el) in enumerate(graph.loads):
        if os.path.dirname(f) != CONFIG_DIR and i < last_config:
            problems.append('%s: %s is loaded before the configuration files it overrides' % (
                where(el), f))
    return problems


def check_rviz_frames(graph, n):
    problems = []
    for node in graph.nodes:
        if (node.pkg, node.type) != ('rviz', 'rviz'):
            continue
        words = node.args.split()
        if '-d' not in words:
            continue
        path = words[words.index('-d') + 1]
        with open(path) as f:
            vm = yaml.safe_load(f)['Visualization Manager']
        frames = [('Fixed Frame', vm['Global Options']['Fixed Frame'])]
        for d in vm['Displays']:
            if d.get('Class') == 'rviz/TF':
                frames += [(d['Name'], k) for k in d.get('Frames', {}) if k != 'All Enabled']
        for display, frame in frames:
            if not n.frame(frame):
                problems.append('%s: %s (loaded by %s), %s: frame "%s" is no names.h frame' % (
                    rel(path), display, where(node.el), display, frame))
    return problems


CHECKS = (check_node_names, check_remaps, check_params, check_required_nodes)


def all_problems(graph, n, roots=()):
    problems = []
    for check in CHECKS:
        problems += check(graph, n)
    for root in roots:
        problems += check_topic_tokens(root, n)
    return problems


# ---------------------------------------------------------------------------------------------
# Tests

class ProblemsMixin(object):
    def assertNoProblems(self, problems):
        problems = list(dict.fromkeys(problems))  # the same element seen by several layouts
        if problems:
            self.fail('%d mismatch(es) between the launch files and %s:\n  %s' % (
                len(problems), rel(NAMES_H), '\n  '.join(problems)))


class HeaderTest(unittest.TestCase):
    def test_plausible_counts(self):
        n = names()
        self.assertGreaterEqual(len(n.of('nodes')), 8, n.of('nodes'))
        self.assertGreaterEqual(len(n.of('topics')), 10, n.of('topics'))
        self.assertGreaterEqual(len(n.of('services')), 3, n.of('services'))
        self.assertGreaterEqual(len(n.of('frames')), 7, n.of('frames'))
        self.assertGreaterEqual(len(n.of('params')), 3, n.of('params'))
        self.assertGreaterEqual(len(n.list('kRequiredNodes')), 5)
        self.assertGreaterEqual(len(n.list('kPlantNamespaces')), 5)
        self.assertGreaterEqual(len(n.list('kOnboardNamespaces')), 5)

    def test_lists_refer_to_declared_names(self):
        n = names()
        self.assertLessEqual(set(n.list('kRequiredNodes')), n.nodes)
        self.assertNotIn(n.s('kTruthDynamics'), n.list('kRequiredNodes'))  # it is the waiter
        for k in ('kRequiredNodes', 'kPlantNamespaces', 'kOnboardNamespaces'):
            self.assertEqual(len(set(n.list(k))), len(n.list(k)), k)
        self.assertEqual(n.list('kTickNodes'), [n.s('kTruthDynamics')] + n.list('kRequiredNodes'))
        publishers = n.pairs['kTopicPublishers'][0]
        topics = [t for t, _ in publishers]
        self.assertEqual(len(set(topics)), len(topics), topics)
        for topic, node in publishers:
            self.assertIn(topic.lstrip('/'), n.topics, topic)
            self.assertIn(node, n.nodes, topic)
        for k, (v, section, line) in n.strings.items():
            self.assertRegex(v, r'^/?[a-z_]+(/[a-z_]+)*$' if section != 'frames' else
                             r'^[a-z_]+$', '%s:%d %s' % (rel(NAMES_H), line, k))

    def test_parser_refuses_what_it_cannot_read(self):
        good = '// ---- nodes\nconstexpr const char* kA = "a";\n'
        self.assertEqual(Names(good, 'x.h', require=False).s('kA'), 'a')
        for bad, why in (
                (good + 'inline constexpr const char* kB = kA;\n', 'cannot parse'),
                (good + 'inline constexpr std::array<const char*, 3> kL = {kA, "b"};\n',
                 'size 3 but 2'),
                (good + 'inline constexpr std::array<const char*, 1> kL = {kZ};\n', 'refers to'),
                (good + 'inline constexpr std::array<std::pair<const char*, const char*>, 1> '
                 'kP = {{{kA, kA, kA}}};\n', 'a pair of 3'),
                (good + 'inline constexpr std::array<std::pair<const char*, const char*>, 2> '
                 'kP = {{{kA, kA}}};\n', 'size 2 but 1'),
                (good + 'inline const std::string kS = "s";\n', 'supported constexpr form'),
                ('constexpr const char* kA = "a";\n', 'before any'),
                ('// ---- widgets\nconstexpr const char* kA = "a";\n', 'unknown section')):
            with self.assertRaisesRegex(HeaderError, why, msg=bad):
                Names(bad, 'x.h', require=False)
        with self.assertRaisesRegex(HeaderError, 'no kRequiredNodes'):
            Names(good, 'x.h')

    def test_parser_reads_comments_and_line_breaks(self):
        text = ('// ---- nodes\n/* "k" */ inline constexpr const char* kA = "a"; // kZ = "z"\n'
                'inline constexpr std::array<const char*, 2> kL = {\n  kA,  // first\n  "b"};\n'
                '// ---- topics\ninline constexpr char kT[] = "sim/" "state";\n'
                'inline constexpr unsigned kQ = 10u;\n')
        n = Names(text, 'x.h', require=False)
        self.assertEqual((n.s('kA'), n.list('kL'), n.s('kT')), ('a', ['a', 'b'], 'sim/state'))
        self.assertEqual((n.strings['kT'][1:], n.numbers['kQ']), (('topics', 7), '10u'))
        pairs = ('// ---- topics\ninline constexpr std::array<std::pair<const char*, const char*>, '
                 '2> kP = {{\n  {"a", "b"},  // one\n  {"c", "d"},\n}};\n')
        self.assertEqual(Names(pairs, 'x.h', require=False).pairs['kP'][0],
                         [('a', 'b'), ('c', 'd')])


class LaunchModelTest(unittest.TestCase):
    def test_every_launch_file_is_evaluated(self):
        files = launch_files()
        self.assertGreaterEqual(len([f for f in files if f.endswith('.launch')]), 6)
        self.assertGreaterEqual(len([f for f in files if f.endswith('.test')]), 10)
        walked = set().union(*(g.files for g in graphs()))
        self.assertEqual(sorted(rel(f) for f in set(files) - walked), [])

    def test_every_element_is_instantiated(self):
        # A node or parameter under a condition no evaluation meets would escape the checks.
        visited = set().union(*(g.visited for g in graphs()))
        missed = []
        for path in launch_files():
            for el in _parsed(path).iter():
                if el is not _parsed(path) and (el.file, el.line, el.tag) not in visited:
                    missed.append(where(el))
        self.assertEqual(missed, [], 'add an evaluation to evaluation_plan() that reaches these')

    def test_plausible_graphs(self):
        self.assertGreaterEqual(sum(len(g.nodes) for g in graphs()), 50)
        self.assertGreaterEqual(len(graphs()), 20)

    def test_substitution(self):
        args = {'monitor': 'true', 'record': 'False', 'n': '2'}
        el = _parsed(launch_path('mission.launch'))
        self.assertEqual(resolve("$(eval '[a' + (', m' if arg('monitor') else '') + "
                                 "(', r' if record else '') + ']')", args, el), '[a, m]')
        self.assertEqual(resolve('x $(arg n)/$(find cubesat_adcs)', args, el), 'x 2/' + ROOT)
        self.assertEqual(resolve("$(eval optenv('ADCS_CONFIG_DIR', find('cubesat_adcs') + "
                                 "'/config'))", args, el), CONFIG_DIR)
        with self.assertRaisesRegex(LaunchError, 'not declared'):
            resolve('$(arg nope)', args, el)


class NamesInLaunchFilesTest(ProblemsMixin, unittest.TestCase):
    def test_graph_node_names(self):
        self.assertNoProblems(sum((check_node_names(g, names()) for g in graphs()), []))

    def test_remaps(self):
        self.assertGreaterEqual(sum(len(g.remaps) for g in graphs()), 1)
        self.assertNoProblems(sum((check_remaps(g, names()) for g in graphs()), []))

    def test_topic_like_values(self):
        self.assertNoProblems(sum((check_topic_tokens(_parsed(f), names())
                                   for f in launch_files()), []))

    def test_parameters(self):
        self.assertNoProblems(sum((check_params(g, names()) for g in graphs()), []))

    def test_required_nodes_param(self):
        graph_launches = [g for g in graphs() if names().s('kTruthDynamics') in g.started()]
        self.assertGreaterEqual(len(graph_launches), 15)
        self.assertNoProblems(sum((check_required_nodes(g, names()) for g in graph_launches), []))

    def test_required_nodes_equal_header_list(self):
        n = names()
        required = n.list('kRequiredNodes')
        for layout, _ in MISSION_LAYOUTS:
            for monitor, record, extra in (
                    ('false', 'false', []), ('true', 'false', [n.s('kMissionMonitor')]),
                    ('true', 'true', [n.s('kMissionMonitor'), n.s('kMissionRecorder')])):
                label, args = mission_args(layout, monitor, record)
                g = evaluate(label, [(launch_path('mission.launch'), args)])
                p = g.params['/%s/%s' % (n.s('kTruthDynamics'), REQUIRED_NODES_PARAM)]
                self.assertEqual(p.value, required + extra, '%s: %s vs names.h kRequiredNodes'
                                 % (label, where(p.el)))

    def test_every_layout_starts_the_required_nodes(self):
        n = names()
        wanted = set(n.list('kRequiredNodes')) | {n.s('kTruthDynamics')}
        problems = []
        for g in graphs():
            if g.label.startswith('mission.launch') or g.label.startswith('hardware'):
                for node in sorted(wanted - g.started()):
                    problems.append('%s: does not start %s (names.h kRequiredNodes)' % (
                        g.label, n.const('nodes', node)))
        layouts = {g.label.split()[1] for g in graphs() if g.label.startswith('mission.launch')}
        self.assertEqual(layouts, {name for name, _ in MISSION_LAYOUTS})
        self.assertNoProblems(problems)

    def test_config_namespaces(self):
        self.assertNoProblems(check_config_namespaces(
            evaluate('config.launch', [(launch_path('config.launch'), {})]), names()))

    def test_every_graph_launch_loads_the_configuration(self):
        n, problems = names(), []
        for g in graphs():
            loaded = {os.path.splitext(os.path.basename(f))[0] for ns, f, _ in g.loads
                      if os.path.dirname(f) == CONFIG_DIR}
            if g.started() and not n.namespaces <= loaded:
                problems.append('%s: starts %s but loads only %s of %s' % (
                    g.label, sorted(g.started()), sorted(loaded), sorted(n.namespaces)))
        self.assertNoProblems(problems)

    def test_rviz_frames(self):
        rviz = [g for g in graphs() if any(node.pkg == 'rviz' for node in g.nodes)]
        self.assertGreaterEqual(len(rviz), 1)
        self.assertNoProblems(sum((check_rviz_frames(g, names()) for g in rviz), []))

    def test_listed_exceptions_are_used(self):
        used_names = {(rel(node.el.file), node.name) for g in graphs() for node in g.nodes}
        self.assertEqual(set(NODE_NAME_EXCEPTIONS) - used_names, set())
        used_targets = {to.lstrip('/') for g in graphs() for _, to, _ in g.remaps}
        self.assertEqual(set(REMAP_TARGETS) - used_targets, set())
        self.assertEqual(set(REMAP_TARGETS) & (names().topics | names().services), set())

    def test_test_nodes_announce_one_ready_name(self):
        tests = {}
        for g in graphs():
            for node in g.nodes:
                if node.kind()[0] == 'test':
                    tests[rel(executable_source(node))] = ready_names(executable_source(node))
        self.assertGreaterEqual(len(tests), 5)
        self.assertEqual({t: r for t, r in tests.items() if len(r) > 1}, {})


SELFTEST = '/virtual/selftest.launch'
SELFTEST_XML = '''<launch>
  <arg name="who" default="gyro_sensor"/>
  <param name="adcs/manger" value="/adcs_manager"/>
  <param name="mission/durration_s" value="10"/>
  <rosparam param="truth_dynamics/required_nodes"
    >[gyro, star_traker, estimator, mode_manager, allocator]</rosparam>
  <node pkg="cubesat_adcs" type="truth_dynamics_node" name="truth_dynamics"/>
  <node pkg="cubesat_adcs" type="gyro_node" name="$(arg who)"/>
  <node pkg="cubesat_adcs" type="estimator_node" name="estimator">
    <remap from="fsw/atitude" to="fsw/attitude"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="mode_manager" args="load cubesat_adcs/ModeManager mgr"/>
  <node pkg="cubesat_adcs" type="allocator_node" name="alocator"/>
  <node pkg="rosbag" type="play" name="player" args="--topics /sensors/gyr /fsw/attitude"/>
  <node pkg="cubesat_adcs" type="star_tracker_node" name="star_tracker"/>
</launch>
'''


class SelfTest(unittest.TestCase):
    """The checks report a wrong launch file (they cannot pass vacuously), not a right one."""

    def test_wrong_names_are_reported(self):
        n = names()
        g = evaluate('selftest', [(SELFTEST, {})], sources={SELFTEST: SELFTEST_XML})
        problems = all_problems(g, n, [parse_xml(SELFTEST, SELFTEST_XML)])
        text = '\n'.join(problems)
        for expected in (
                # node name (from an arg) and the constant it should be
                r'selftest.launch:8 <node name="\$\(arg who\)">: runs the gyro node under the '
                r'name "gyro_sensor"; names.h kGyro = "gyro"',
                r':13 <node name="alocator">: runs the allocator node under the name "alocator";'
                r' names.h kAllocator = "allocator"',
                r':10 <remap from="fsw/atitude">: remap from "fsw/atitude": not a names.h topic',
                r':3 <param name="adcs/manger">: /adcs/manger is not a names.h parameter',
                r':4 <param name="mission/durration_s">: .*no such key',
                r'lists "star_traker", but no node of this launch announces it',
                r'lacks "star_tracker"|does not start with names.h kRequiredNodes',
                r'loads into manager "mgr", which this launch .* does not start',
                r':14 <node name="player"> args: "/sensors/gyr" looks like a topic',
                r':3 <param name="adcs/manger"> name: "adcs/manger" looks like a topic'):
            self.assertRegex(text, expected)
        self.assertNotIn('"/fsw/attitude"', text)  # a right topic is not reported

    def test_right_launch_is_accepted(self):
        right = SELFTEST_XML.replace('gyro_sensor', 'gyro').replace('manger', 'manager') \
            .replace('durration', 'duration').replace('traker', 'tracker') \
            .replace('fsw/atitude', 'fsw/attitude').replace('alocator', 'allocator') \
            .replace('/sensors/gyr ', '/sensors/gyro ').replace(' mgr"', ' adcs_manager"') \
            .replace('<node pkg="rosbag"', '<node pkg="nodelet" type="nodelet" '
                     'name="adcs_manager" args="manager"/>\n  <node pkg="rosbag"')
        g = evaluate('selftest right', [(SELFTEST, {})], sources={SELFTEST: right})
        self.assertEqual(all_problems(g, names(), [parse_xml(SELFTEST, right)]), [])
        self.assertEqual(g.started(), {'truth_dynamics'} | set(names().list('kRequiredNodes')))


if __name__ == '__main__':
    unittest.main()
