"""Generate the C++ header cubesat_adcs/bridge/names.h from the registry names.yaml.

Run by CMake at build time (CMakeLists.txt, into the devel space's include directory):
    python3 -m adcs_names.cpp_header REGISTRY.yaml OUT.h
The header declares, in namespace adcs::names, one namespace per kind of name (node, topic,
service, frame, param: a key k + CamelCase, topics.gyro -> topic::kGyro), the lists
(kRequiredNodes, kTopicPublishers, ...), the numbers (kTickQueue) and the modes (mode::k<Mode>,
mode::kCount, mode::kNames, the mode sets mode::k<Set> with mode::isIn(set, number), and the
X-macro ADCS_NAMES_MODES(X) that calls X(NAME, k<Mode>) for each, which the bridge uses to tie
them to adcs::Mode and the message constants).
"""

import os
import sys
import textwrap

if __package__ in (None, ''):  # run as a file: make the package importable
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from adcs_names.registry import Registry  # noqa: E402
else:
    from .registry import Registry

WIDTH = 100


def camel(key):
    """names.yaml key -> C++ constant: star_tracker -> kStarTracker, DETUMBLE_COARSE ->
    kDetumbleCoarse."""
    return 'k' + ''.join(part[:1].upper() + part[1:].lower() for part in key.split('_'))


def doc_lines(doc, indent=''):
    if not doc:
        return []
    prefix = indent + '/// '
    return textwrap.wrap(' '.join(doc.split()), WIDTH - len(prefix), initial_indent=prefix,
                         subsequent_indent=prefix, break_on_hyphens=False)


def _quoted(s):
    return '"%s"' % s


def _initializer(head, items, tail):
    """head + items joined + tail, on one line if it fits in WIDTH, else one item a line."""
    line = head + ', '.join(items) + tail
    if len(line) <= WIDTH:
        return [line]
    return [head.rstrip()] + ['    %s,' % i for i in items] + [tail.lstrip(' ')]


def section_lines(registry):
    out = []
    for section in registry.sections.values():
        out += ['', 'namespace %s {' % section.kind]
        for e in section.entries.values():
            out += doc_lines(e.doc)
            out.append('inline constexpr const char* %s = "%s";' % (camel(e.key), e.name))
        out.append('}  // namespace %s' % section.kind)
    return out


def list_lines(registry):
    out = []
    for lst in registry.lists.values():
        out.append('')
        out += doc_lines(lst.doc)
        name, n = camel(lst.key), len(lst.items)
        if lst.kind == 'topic_nodes':
            items = ['{topic::%s, node::%s}' % (camel(t), camel(k)) for t, k in lst.items]
            head = ('inline constexpr std::array<std::pair<const char*, const char*>, %d> %s = {{'
                    % (n, name))
            out += _initializer(head, items, '}};')
        else:
            items = (['node::' + camel(k) for k in lst.items] if lst.kind == 'nodes' else
                     [_quoted(s) for s in lst.items])
            head = 'inline constexpr std::array<const char*, %d> %s = {' % (n, name)
            out += _initializer(head, items, '};')
    for e in registry.numbers.values():
        out += [''] + doc_lines(e.doc)
        out.append('inline constexpr unsigned %s = %d;' % (camel(e.key), e.name))
    return out


def mode_lines(registry):
    modes = list(registry.mode.numbers.items())
    out = ['', '/// The flight software\'s modes by number (ModeStatus.msg MODE_*, adcs::Mode).',
           'namespace mode {']
    out += ['inline constexpr int %s = %d;' % (camel(m), v) for m, v in modes]
    out.append('inline constexpr int kCount = %d;' % len(modes))
    out.append('/// Each mode\'s name, indexed by its number.')
    out += _initializer('inline constexpr std::array<const char*, %d> kNames = {' % len(modes),
                        [_quoted(m) for m, _ in modes], '};')
    for ms in registry.mode_sets.values():
        out += doc_lines(ms.doc)
        out += _initializer('inline constexpr std::array<int, %d> %s = {' % (
            len(ms.modes), camel(ms.key)), [camel(m) for m in ms.modes], '};')
    if registry.mode_sets:
        out += ['/// Whether the mode numbered `mode` is one of `set` (a mode set above).',
                'template <std::size_t N>',
                'constexpr bool isIn(const std::array<int, N>& set, int mode) {',
                '  for (int m : set) {',
                '    if (m == mode) return true;',
                '  }',
                '  return false;',
                '}']
    out.append('}  // namespace mode')
    return out


def macro_lines(registry):
    """ADCS_NAMES_MODES(X): X(NAME, constant of names::mode) for each mode (a macro: outside
    the namespace)."""
    body = ['  X(%s, %s)' % (m, camel(m)) for m in registry.mode.numbers]
    lines = ['#define ADCS_NAMES_MODES(X)'] + body
    width = max(len(line) for line in lines[:-1]) + 1
    return ['', '/// X(NAME, constant) for each mode of the registry in number order, e.g.',
            '/// X(SAFE, kSafe): the bridge ties names::mode, adcs::Mode and ModeStatus.msg.'] + [
        line.ljust(width) + '\\' for line in lines[:-1]] + [lines[-1]]


def header(registry, source):
    lines = ['// Generated at build time from %s by src/adcs_names/cpp_header.py:' % source,
             '// edit the registry, not this file. Every ROS name of the graph (nodes, topics,',
             '// services, tf frames, parameters), the lists, the queue size, the modes and the',
             '// mode sets (the registry says what each is).',
             '#pragma once', '', '#include <array>', '#include <cstddef>', '#include <utility>', '',
             'namespace adcs::names {']
    lines += section_lines(registry) + list_lines(registry) + mode_lines(registry)
    lines += ['', '}  // namespace adcs::names'] + macro_lines(registry)
    return '\n'.join(lines) + '\n'


def main(argv):
    if len(argv) != 3:
        sys.stderr.write('usage: cpp_header.py REGISTRY.yaml OUT.h\n')
        return 2
    registry = Registry.load(argv[1])
    text = header(registry, 'src/adcs_names/' + os.path.basename(argv[1]))
    os.makedirs(os.path.dirname(os.path.abspath(argv[2])), exist_ok=True)
    tmp = argv[2] + '.tmp'
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, argv[2])  # a concurrent compiler never reads half a header
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
