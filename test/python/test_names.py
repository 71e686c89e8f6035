"""The launch files and the code against the registry src/adcs_names/names.yaml, without a
ROS master.

The registry holds every ROS name of the graph (the build generates the C++ header
cubesat_adcs/bridge/names.h from it; Python reads it through adcs_names); launch/*.launch
and test/integration/*.test, test/nodes/*.test (roslaunch XML too) repeat some of them by hand. A wrong name there is not cosmetic: a node
accepts inputs only from the caller id of their publisher ("/" + the registry's node name,
lists.topic_publishers), adcs_graph refuses an unknown entry of ~nodes, and the truth
ticks only once every name of truth_dynamics/required_nodes has been announced on adcs/ready,
so a graph node started under another name, or a required node that no layout starts, drops
every message or hangs the mission.

The registry is read by adcs_names.registry (which refuses what it cannot read, naming the
key), the launch files with xml.etree (expat for the line
numbers) and evaluated as roslaunch would: <arg> defaults and values, $(arg)/$(find)/$(env)/
$(optenv) and $(eval), if/unless, <include>, <group ns>, <node>/<test>, <remap>, <param>,
<rosparam>. $(optenv X default) always takes the default (the package's config/, whatever
ADCS_CONFIG_DIR says). Each layout of mission.launch (standalone processes, nodelets in one
manager, one_process adcs_graph; monitor and recorder on and off; rviz), the hardware-in-the-
loop split (sim.launch with fsw.launch), replay.launch, rviz.launch, config.launch and every
test/integration/*.test and test/nodes/*.test is evaluated; every element of every file must be instantiated by one
of them, so no branch escapes the checks. Checked:
  - the registry: plausible counts; list entries declared; lists.topic_publishers pairs each
    per-tick topic once with a node; lists.tick_nodes is the truth and lists.required_nodes;
    its modes are msg/ModeStatus.msg's MODE_* constants; the generated header declares every
    adcs::names constant the C++ code uses; a malformed registry is refused naming the key;
  - no C++ or Python source spells a registry name as a string literal (the rule is at
    SCANNED_DIRS below; LITERAL_EXCEPTIONS lists the files not converted yet);
  - a graph node (cubesat_adcs <x>_node executable, nodelet cubesat_adcs/<X> of
    nodelet_plugins.xml, or an entry of adcs_graph's ~nodes) runs under its registry name,
    and a node that carries a registry node name runs that node;
  - every <remap> from/to is a registry topic or service (to: or a listed new topic);
  - every topic-like token (sim/..., fsw/..., /sensors/gyro in rosbag's args) in any
    attribute or text is a registry topic, service or parameter (or a config key);
  - every global parameter set by a launch file is a registry parameter (adcs/...), a key of a
    registry configuration namespace that exists in config/*.yaml, or a private parameter of a
    registry node; adcs/config_dir is the directory config.launch loads; adcs/manager names
    the process that hosts the graph (nodelet manager or adcs_graph) and is unset otherwise;
    adcs/trusted_publisher is "*" or a node of the same launch;
  - truth_dynamics/required_nodes: lists.required_nodes in its order, plus exactly the other
    ready-announcing nodes of that launch (monitor, recorder, the test node of a .test: its
    ready name read from the test's source); a node-level test of the truth alone (test/nodes,
    none of lists.required_nodes started) lists only its test node; every entry is started (else the truth waits
    forever) and every started graph node is waited for; mission.launch with the monitor off
    gives lists.required_nodes itself in every layout;
  - every layout of mission.launch starts the truth and every lists.required_nodes node
    exactly once;
    every nodelet loads into a manager the same launch starts;
  - config.launch loads exactly the namespaces of lists.plant_namespaces + onboard_namespaces (the
    top-level keys of config/*.yaml, one per file named after it), at the root, before the
    override file; every launch that starts a graph node loads them;
  - the frames of the rviz config that rviz.launch loads are registry frames;
  - a wrong in-memory launch file, registry and source are reported (so these checks cannot pass
    vacuously), and a correct one is not.

Run: /usr/bin/python3 -m unittest discover -s test/python -p test_names.py   or
     nosetests3 test/python/test_names.py
"""

import ast
import builtins
import functools
import glob
import io
import math
import os
import re
import sys
import tokenize
import unittest
import xml.etree.ElementTree as ET
import xml.parsers.expat as expat

import yaml

try:
    from adcs_names import cpp_header, registry
except ImportError:  # run without the workspace's environment: the source tree's module
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..',
                                    'src'))
    from adcs_names import cpp_header, registry

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
REGISTRY = os.path.join(ROOT, 'src', 'adcs_names', 'names.yaml')
PLUGINS_XML = os.path.join(ROOT, 'nodelet_plugins.xml')
CONFIG_DIR = os.path.join(ROOT, 'config')
PACKAGE = 'cubesat_adcs'


def rel(path):
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + os.sep) else path


# ---------------------------------------------------------------------------------------------
# The registry (src/adcs_names/names.yaml, read by adcs_names.registry, which validates it)

class Names(object):
    """The registry as the checks below use it: names by section, lists, labels for messages."""

    def __init__(self, registry):
        self.registry = registry

    def of(self, section):
        """{key: name} of one section (nodes, topics, services, frames, params)."""
        return dict(self.registry.sections[section].items())

    def const(self, section, value):
        """'names.yaml <section>.<key> = "name"' of the entry with this name (or '-')."""
        for k, v in sorted(self.of(section).items()):
            if v == value or v.lstrip('/') == value.lstrip('/'):
                return 'names.yaml %s.%s = "%s"' % (section, k, v)
        return '-'

    def list(self, key):
        """The names (or strings) of lists.<key>."""
        return list(self.registry.names_of(key))

    @property
    def nodes(self):
        return set(self.of('nodes').values())

    @property
    def topics(self):
        """Topics without the leading '/' (the registry's are relative, but for /clock)."""
        return {v.lstrip('/') for v in self.of('topics').values()}

    @property
    def services(self):
        return {v.lstrip('/') for v in self.of('services').values()}

    @property
    def params(self):
        return {'/' + v.lstrip('/') for v in self.of('params').values()}

    @property
    def namespaces(self):
        return set(self.list('plant_namespaces')) | set(self.list('onboard_namespaces'))

    def frame(self, name):
        frames = self.of('frames')
        if name in frames.values():
            return True
        return any(k.endswith('_prefix') and re.fullmatch(re.escape(v) + r'\d+', name)
                   for k, v in frames.items())

    def s(self, dotted):
        """The name of 'section.key', e.g. s('nodes.truth_dynamics')."""
        section, key = dotted.split('.')
        return self.registry.sections[section][key]


@functools.lru_cache(maxsize=None)
def names():
    return Names(registry.Registry.load(REGISTRY))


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
        """(kind, registry node it runs or None, nodelet manager it loads into or None)."""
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
        """[(registry node, how, Node)] of the graph nodes this launch starts or hosts."""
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


# The directories of the .test files (rostest) and of their test executables.
TEST_DIRS = (os.path.join(ROOT, 'test', 'integration'), os.path.join(ROOT, 'test', 'nodes'))


def test_files():
    return sorted(sum((glob.glob(os.path.join(d, '*.test')) for d in TEST_DIRS), []))


def launch_files():
    return sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch')) + test_files())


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
    for path in test_files():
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
# Remap targets that are new topics, not registry ones.
REMAP_TARGETS = {
    'replay/attitude': 'replay.launch: the re-estimated attitude, next to the recorded '
                       'fsw/attitude (README "Replay", test_replay.py)',
    'replay/faults': 'replay.launch: the re-estimation\'s fault verdicts, next to the recorded '
                     'fsw/faults',
    'replay/estimator_health': 'replay.launch: the re-estimation\'s health, next to the '
                               'recorded fsw/estimator_health',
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
                problems.append('%s: %s/%s runs "%s", no node of the registry (nodes: %s)' % (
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
                    problems.append('%s: ~nodes entry "%s" is no registry node (nodes: %s)' % (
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
            problems.append('%s: remap from "%s": not a registry topic or service' % (where(el),
                                                                                     frm))
        if to.lstrip('/') not in known and to.lstrip('/') not in REMAP_TARGETS:
            problems.append('%s: remap to "%s": not a registry topic or service (nor one of the '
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
                problems.append('%s %s: "%s" looks like a topic of the graph but is no registry '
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
                problems.append('%s: %s is not a registry parameter (%s)' % (
                    w, full, ', '.join('%s = "%s"' % kv for kv in sorted(n.of('params').items()))))
        elif parts[0] in n.namespaces:
            if not config_has(parts):
                problems.append('%s: %s: config/%s.yaml has no such key (a registry '
                                'configuration namespace; a typo is read by no node)' % (
                                    w, full, parts[0]))
        elif parts[0] in ('plant', 'onboard'):
            side = n.list('plant_namespaces' if parts[0] == 'plant' else 'onboard_namespaces')
            if len(parts) < 2 or parts[1] not in side or not config_has(parts[1:]):
                problems.append('%s: %s: not a key of the %s side\'s namespaces %s' % (
                    w, full, parts[0], side))
        elif parts[0] not in n.nodes:
            problems.append('%s: %s: its namespace "%s" is no registry configuration namespace, '
                            'node or parameter' % (w, full, parts[0]))
    for const, check in (('params.config_dir', 'dir'), ('params.manager', 'manager'),
                         ('params.trusted_publisher', 'publisher')):
        full = '/' + n.s(const).lstrip('/')
        p = graph.params.get(full)
        if check == 'manager' and hosts and p is None:
            problems.append('%s: the graph runs in %s but %s (names.yaml %s) is not set' % (
                graph.label, sorted(hosts), full, const))
        if p is None:
            continue
        value, w = str(p.value), p.where()
        if check == 'dir' and config_dirs and {value} != config_dirs:
            problems.append('%s: %s = "%s", but the configuration is loaded from %s' % (
                w, full, value, sorted(config_dirs)))
        if check == 'manager' and ns_join('/', value) not in (hosts or managers):
            problems.append('%s: %s = "%s" (names.yaml %s) is not the process hosting the graph '
                            'in this launch (%s)' % (w, full, value, const, sorted(hosts) or
                                                     'none: standalone processes'))
        if check == 'publisher' and value != '*' and ns_join('/', value) not in node_names:
            problems.append('%s: %s = "%s" (names.yaml %s) is no node of this launch' % (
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
        path = os.path.join(os.path.dirname(node.el.file), candidate)
        if os.path.dirname(node.el.file) in TEST_DIRS and os.path.isfile(path):
            return path
    raise LaunchError('%s: no source of test executable %s beside it (test/integration, '
                      'test/nodes)' % (where(node.el), node.type))


@functools.lru_cache(maxsize=None)
def ready_names(path):
    """The names a test executable announces on adcs/ready (literal strings in its source)."""
    with open(path) as f:
        text = f.read()
    return frozenset(m for p in READY_PATTERNS for m in re.findall(p, text))


def check_required_nodes(graph, n):
    truth_node = n.s('nodes.truth_dynamics')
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
        return ['%s: %s is not set (the truth would wait for names.yaml lists.required_nodes, fine, but '
                'the launch files always set it)' % (graph.label, full)]
    w, value = p.where(), p.value
    if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
        return ['%s: %s = %r is not a list of node names' % (w, full, value)]
    problems, required = [], n.list('required_nodes')
    if started == {truth_node}:
        required = []  # the truth alone (test/nodes): its test nodes play the flight software
    at = '%s (evaluated for %s)' % (w, graph.label)
    if value[:len(required)] != required:
        problems.append('%s: %s = %s does not start with names.yaml lists.required_nodes = %s' % (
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
    sides = {'lists.plant_namespaces': n.list('plant_namespaces'),
             'lists.onboard_namespaces': n.list('onboard_namespaces')}
    for const, side in sorted(sides.items()):
        for ns in side:
            if ns not in loaded:
                problems.append('%s: names.yaml %s lists "%s", which no configuration file of %s '
                                'loads' % (graph.label, const, ns, rel(CONFIG_DIR)))
    for ns in sorted(set(loaded) - n.namespaces):
        problems.append('%s: namespace "%s" is loaded but in neither names.yaml lists.plant_namespaces '
                        'nor lists.onboard_namespaces: no node reads it' % (loaded[ns], ns))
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
                problems.append('%s: %s (loaded by %s), %s: frame "%s" is no registry frame' % (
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
# Name literals in the code: the registry is their one source

# What is scanned: C++ (src/, include/, test/: .cpp, .h) and Python (src/, test/: .py, and the
# Python scripts of scripts/). A string literal is a name literal when its whole text is
#   - a topic, service or parameter of the registry, a relative one also with a leading '/';
#   - such a name with a ROS name below it ("/sim/mission_status/state" for rostopic echo,
#     "/adcs/failures/" + node), unless the whole is a key of config/*.yaml
#     ("sensors/gyro/rate_hz");
#   - a node or frame name of the registry, or a frame prefix followed by a digit (jet_1),
#     a node name also as its caller id ("/allocator"), unless it is also (without the '/')
#     a key of config/*.yaml (at any depth) or a configuration namespace, which the
#     configuration code spells as such ("gyro" of sensors/gyro, "estimator");
#   - in Python, a mode name of the registry (adcs_names.mode / MODES, or the message's
#     MODE_* constants, say it).
# Not scanned: the registry and its generator (src/adcs_names/), this test (its self-tests spell
# names on purpose), the ROS-free core and the headless tools (src/core, src/tools: no graph,
# their "allocator", "jet_", "sun" are report and column labels), the launch, .test and rviz files (the launch checks above hold them to the
# registry), documents and messages. A literal that only contains a name (a config key such as
# "sensors/gyro/arw_deg_sqrt_h", a message such as "sim/state is late") is not a name literal.
SCANNED_DIRS = ('src', 'include', 'test', 'scripts')
NOT_SCANNED = ('src/adcs_names/', 'test/python/test_names.py', 'src/core/',
               'include/cubesat_adcs/core/', 'src/tools/')
# Files that may spell registry names as literals, each with its reason (none since issue 24);
# the test fails once a file no longer needs its entry, so the table only shrinks.
LITERAL_EXCEPTIONS = {}


def scanned_files():
    out = []
    for top in SCANNED_DIRS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(ROOT, top)):
            dirnames[:] = sorted(d for d in dirnames if d != '__pycache__')
            for f in sorted(filenames):
                path = os.path.join(dirpath, f)
                r = rel(path)
                if r.startswith(NOT_SCANNED):
                    continue
                if f.endswith(('.cpp', '.h')):
                    out.append((path, 'cpp'))
                elif f.endswith('.py') or (top == 'scripts' and _is_python_script(path)):
                    out.append((path, 'py'))
    return out


def _is_python_script(path):
    with open(path, 'rb') as f:
        return re.match(rb'#!.*python', f.readline()) is not None


def cpp_literals(text):
    """[(line, text)] of the string literals of C++ source (comments and char literals
    skipped; raw strings R"d(...)d" read as written; escapes kept as written)."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith('//', i):
            i = text.find('\n', i)
            i = n if i < 0 else i
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            i = n if j < 0 else j + 2
        elif text[i] == 'R' and text.startswith('"', i + 1) and not text[i - 1:i].isalnum():
            m = re.compile(r'R"([^(\s]*)\(').match(text, i)
            end = text.find(')%s"' % m.group(1), m.end())
            out.append((text.count('\n', 0, i) + 1, text[m.end():end]))
            i = end + len(m.group(1)) + 2
        elif text[i] in '"\'':
            j = i + 1
            while j < n and text[j] != text[i]:
                j += 2 if text[j] == '\\' else 1
            if text[i] == '"':
                out.append((text.count('\n', 0, i) + 1, text[i + 1:j]))
            i = j + 1
        else:
            i += 1
    return out


def py_literals(text):
    """[(line, text)] of the string literals of Python source (f-strings: their text)."""
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type != tokenize.STRING:
            continue
        try:
            value = ast.literal_eval(tok.string)
        except ValueError:  # an f-string: its text between the quotes
            value = re.sub(r'^[A-Za-z]*("""|\'\'\'|"|\')(.*)\1$', r'\2', tok.string, flags=re.S)
        if isinstance(value, str):
            out.append((tok.start[0], value))
    return out


@functools.lru_cache(maxsize=None)
def config_keys():
    keys = set()

    def walk(tree):
        if isinstance(tree, dict):
            for k, v in tree.items():
                keys.add(str(k))
                walk(v)
        elif isinstance(tree, list):
            for v in tree:
                walk(v)
    walk(nominal_config())
    return keys


def name_literal_kind(value, n, language):
    """What registry name the literal's whole text is ('topics.gyro', ...), or None."""
    reg = n.registry
    for section in ('topics', 'services', 'params'):
        for key, name in reg.sections[section].items():
            if value == name or value == '/' + name:  # a relative name, or at the root
                return '%s.%s' % (section, key)
            # A name below it: a message field (rostopic echo /sim/mission_status/state) or
            # a parameter per node (/adcs/failures/); a config key (sensors/gyro/rate_hz)
            # is not one.
            rest = value[len(name):] if value.startswith(name) else (
                value[len(name) + 1:] if value.startswith('/' + name) else None)
            if rest and re.fullmatch(r'(/[a-z_]\w*)+/?|/', rest) and not config_has(
                    value.strip('/').split('/')):
                return '%s.%s (with "%s")' % (section, key, rest)
    bare = value[1:] if value.startswith('/') else value
    if bare in config_keys() or bare in n.namespaces:
        return None
    for section in ('nodes', 'frames'):
        for key, name in reg.sections[section].items():
            if value == name or (key.endswith('_prefix') and re.fullmatch(
                    re.escape(name) + r'\d+', value)):
                return '%s.%s' % (section, key)
            if section == 'nodes' and value == '/' + name:  # its caller id
                return '%s.%s' % (section, key)
    if language == 'py' and value in reg.MODES:
        return 'modes.%s' % value
    return None


def name_literals(n, files=None):
    """['file:line: "text" is names.yaml <section>.<key>'] of every name literal found."""
    problems = []
    for path, language in files or scanned_files():
        with open(path, encoding='utf-8') as f:
            text = f.read()
        for line, value in (cpp_literals if language == 'cpp' else py_literals)(text):
            kind = name_literal_kind(value, n, language)
            if kind:
                problems.append('%s:%d: "%s" is names.yaml %s: use the registry (%s)' % (
                    rel(path), line, value, kind, 'adcs::names' if language == 'cpp'
                    else 'adcs_names'))
    return problems


def msg_constants(path, prefix):
    """{NAME: value} of a .msg file's integer constants NAME = value with the prefix."""
    with open(path) as f:
        return {m.group(1)[len(prefix):]: int(m.group(2)) for m in re.finditer(
            r'^\s*u?int\d+\s+(%s\w+)\s*=\s*(\d+)' % prefix, f.read(), re.M)}


# ---------------------------------------------------------------------------------------------
# Tests

class ProblemsMixin(object):
    def assertNoProblems(self, problems):
        problems = list(dict.fromkeys(problems))  # the same element seen by several layouts
        if problems:
            self.fail('%d mismatch(es) between the launch files and %s:\n  %s' % (
                len(problems), rel(REGISTRY), '\n  '.join(problems)))


GOOD_REGISTRY = """
nodes: {a: a, b: b}
topics: {t: sim/t}
services: {s: sim/s}
frames: {f: f, p_prefix: p_}
params: {c: /adcs/c}
lists:
  required_nodes: {nodes: [b]}
  tick_nodes: {doc: the tick, nodes: [a, b]}
  topic_publishers: {topic_nodes: [[t, a]]}
  event_topic_publishers: {topic_nodes: [[t, b]]}
  plant_namespaces: {strings: [x]}
  onboard_namespaces: {strings: [x, y]}
numbers: {tick_queue: {value: 10}}
modes: {ONE: 1, ZERO: 0}
"""


class RegistryTest(unittest.TestCase):
    def test_plausible_counts(self):
        n = names()
        self.assertGreaterEqual(len(n.of('nodes')), 8, n.of('nodes'))
        self.assertGreaterEqual(len(n.of('topics')), 10, n.of('topics'))
        self.assertGreaterEqual(len(n.of('services')), 3, n.of('services'))
        self.assertGreaterEqual(len(n.of('frames')), 7, n.of('frames'))
        self.assertGreaterEqual(len(n.of('params')), 3, n.of('params'))
        self.assertGreaterEqual(len(n.list('required_nodes')), 5)
        self.assertGreaterEqual(len(n.list('plant_namespaces')), 5)
        self.assertGreaterEqual(len(n.list('onboard_namespaces')), 5)
        self.assertGreaterEqual(len(n.registry.MODES), 7)

    def test_lists_refer_to_declared_names(self):
        n = names()
        self.assertLessEqual(set(n.list('required_nodes')), n.nodes)
        self.assertNotIn(n.s('nodes.truth_dynamics'), n.list('required_nodes'))  # the waiter
        for k in ('required_nodes', 'plant_namespaces', 'onboard_namespaces'):
            self.assertEqual(len(set(n.list(k))), len(n.list(k)), k)
        self.assertEqual(n.list('tick_nodes'),
                         [n.s('nodes.truth_dynamics')] + n.list('required_nodes'))
        publishers = n.list('topic_publishers')
        topics = [t for t, _ in publishers]
        self.assertEqual(len(set(topics)), len(topics), topics)
        for topic, node in publishers + n.list('event_topic_publishers'):
            self.assertIn(topic.lstrip('/'), n.topics, topic)
            self.assertIn(node, n.nodes, topic)
        for name, where in n.registry.all_names().items():
            section = where[0][0]
            self.assertRegex(name, r'^/?[a-z_]+(/[a-z_]+)*$' if section != 'frames' else
                             r'^[a-z_]+$', '%s %s' % (rel(REGISTRY), where))

    def test_modes_are_the_message_constants(self):
        # msg/ModeStatus.msg MODE_<name> = <number>; the C++ side static_asserts the same
        # (src/bridge/msg_conversions.cpp) when it builds.
        constants = msg_constants(os.path.join(ROOT, 'msg', 'ModeStatus.msg'), 'MODE_')
        self.assertGreaterEqual(len(constants), 7, constants)
        self.assertEqual(dict(names().registry.mode.numbers), constants)

    def test_registry_refuses_what_it_cannot_read(self):
        good = registry.Registry.from_text(GOOD_REGISTRY, 'x.yaml')
        self.assertEqual((good.node.A, good.topic['t'], good.TOPIC_PUBLISHERS, good.MODES),
                         ('a', 'sim/t', (('sim/t', 'a'),), ('ZERO', 'ONE')))
        for old, new, why in (
                ('nodes: {a: a, b: b}', 'nodes: {a: a, b: b}\nwidgets: {w: w}',
                 'unknown section "widgets"'),
                ('nodes: [b]}', 'nodes: [z]}', r'lists.required_nodes: entry .z. is no key'),
                ('[[t, a]]', '[[t, a, a]]', r'lists.topic_publishers: .* pair'),
                ('[[t, a]]', '[[u, a]]', r'lists.topic_publishers: .* pair'),
                ('{a: a, b: b}', '{a: a, b: a}', r'nodes.b: "a" is also nodes.a'),
                ('{t: sim/t}', '{t: Sim/T}', r'topics.t: "Sim/T" is not a name'),
                ('{c: /adcs/c}', '{c: {name: /adcs/c, dok: x}}', r'params.c: an entry is'),
                ('  event_topic_publishers: {topic_nodes: [[t, b]]}\n', '',
                 'lists.event_topic_publishers is missing'),
                ('{strings: [x, y]}', '{strings: [x, x]}', 'lists.onboard_namespaces: .*repeats'),
                ('{nodes: [b]}', '{nodes: [b], strings: [x]}', 'lists.required_nodes: a list'),
                ('{value: 10}', '{value: -1}', 'numbers.tick_queue'),
                ('ONE: 1', 'ONE: 2', r'modes: the numbers are not 0 \.\. 1'),
                ('ONE: 1', 'one: 1', 'modes.one: a mode is UPPER_CASE')):
            self.assertIn(old, GOOD_REGISTRY)
            with self.assertRaisesRegex(registry.RegistryError, '^x.yaml: .*' + why, msg=new):
                registry.Registry.from_text(GOOD_REGISTRY.replace(old, new), 'x.yaml')

    def test_generated_header_declares_every_cpp_use(self):
        # Every adcs::names constant the C++ code uses is one the generator declares, and each
        # registry name is declared once (a stale rename would only fail the build).
        header = cpp_header.header(names().registry, 'names.yaml')
        declared = set()
        scope = []
        for line in header.splitlines():
            m = re.match(r'namespace (\w+) \{', line)
            if m and m.group(1) != 'adcs::names':
                scope.append(m.group(1))
            elif line.startswith('}  // namespace') and scope:
                scope.pop()
            m = re.match(r'inline constexpr .* (k\w+) = ', line)
            if m:
                declared.add('::'.join(scope + [m.group(1)]))
        for name, where in names().registry.all_names().items():
            self.assertEqual(header.count('= "%s";' % name), len(where), name)
        used = set()
        for path, language in scanned_files():
            if language == 'cpp':
                with open(path) as f:
                    used |= set(re.findall(r'\bnames::((?:\w+::)?k\w+)', f.read()))
        self.assertGreaterEqual(len(used), 40)
        self.assertEqual(sorted(used - declared), [])

    def test_no_name_literals_outside_the_registry(self):
        problems = name_literals(names())
        excepted = [p for p in problems if p.split(':')[0] in LITERAL_EXCEPTIONS]
        self.assertEqual([p for p in problems if p not in excepted], [],
                         'name literals outside the registry (rule: SCANNED_DIRS above)')
        self.assertEqual(sorted(set(LITERAL_EXCEPTIONS) - {p.split(':')[0] for p in excepted}),
                         [], 'an exception no longer needed: remove it')

    def test_name_literals_are_found(self):
        n = names()
        cpp = ('// "sim/state" in a comment\nconst char* a = "/sim/state"; char c = \'"\';\n'
               'auto b = R"x(body)x"; f("sensors/gyro/arw_deg_sqrt_h", "gyro", "jet_7");\n'
               'g("/allocator", "/gyro", "/sim/mission_status/state", "/adcs/failures/");\n')
        self.assertEqual([(line, v, name_literal_kind(v, n, 'cpp')) for line, v in
                          cpp_literals(cpp) if name_literal_kind(v, n, 'cpp')],
                         [(2, '/sim/state', 'topics.truth_state'), (3, 'body', 'frames.body'),
                          (3, 'jet_7', 'frames.jet_prefix'), (4, '/allocator', 'nodes.allocator'),
                          (4, '/sim/mission_status/state',
                           'topics.mission_status (with "/state")'),
                          (4, '/adcs/failures/', 'params.failures (with "/")')])
        py = ('x = {"fsw/set_mode": 1, \'SAFE\': f"{a}body"}  # "eci"\ny = """lvlh"""\n')
        self.assertEqual([(line, v, name_literal_kind(v, n, 'py')) for line, v in
                          py_literals(py) if name_literal_kind(v, n, 'py')],
                         [(1, 'fsw/set_mode', 'services.set_mode'), (1, 'SAFE', 'modes.SAFE'),
                          (2, 'lvlh', 'frames.lvlh')])
        self.assertGreaterEqual(len(scanned_files()), 100)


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
        graph_launches = [g for g in graphs() if names().s('nodes.truth_dynamics') in g.started()]
        self.assertGreaterEqual(len(graph_launches), 15)
        self.assertNoProblems(sum((check_required_nodes(g, names()) for g in graph_launches), []))

    def test_required_nodes_equal_header_list(self):
        n = names()
        required = n.list('required_nodes')
        for layout, _ in MISSION_LAYOUTS:
            for monitor, record, extra in (
                    ('false', 'false', []), ('true', 'false', [n.s('nodes.mission_monitor')]),
                    ('true', 'true', [n.s('nodes.mission_monitor'), n.s('nodes.mission_recorder')])):
                label, args = mission_args(layout, monitor, record)
                g = evaluate(label, [(launch_path('mission.launch'), args)])
                p = g.params['/%s/%s' % (n.s('nodes.truth_dynamics'), REQUIRED_NODES_PARAM)]
                self.assertEqual(p.value, required + extra, '%s: %s vs names.yaml lists.required_nodes'
                                 % (label, where(p.el)))

    def test_every_layout_starts_the_required_nodes(self):
        n = names()
        wanted = set(n.list('required_nodes')) | {n.s('nodes.truth_dynamics')}
        problems = []
        for g in graphs():
            if g.label.startswith('mission.launch') or g.label.startswith('hardware'):
                for node in sorted(wanted - g.started()):
                    problems.append('%s: does not start %s (names.yaml lists.required_nodes)' % (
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
                r'name "gyro_sensor"; names.yaml nodes.gyro = "gyro"',
                r':13 <node name="alocator">: runs the allocator node under the name "alocator";'
                r' names.yaml nodes.allocator = "allocator"',
                r':10 <remap from="fsw/atitude">: remap from "fsw/atitude": not a registry topic',
                r':3 <param name="adcs/manger">: /adcs/manger is not a registry parameter',
                r':4 <param name="mission/durration_s">: .*no such key',
                r'lists "star_traker", but no node of this launch announces it',
                r'lacks "star_tracker"|does not start with names.yaml lists.required_nodes',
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
        self.assertEqual(g.started(), {'truth_dynamics'} | set(names().list('required_nodes')))


if __name__ == '__main__':
    unittest.main()
