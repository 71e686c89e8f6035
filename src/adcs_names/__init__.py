"""The graph's ROS names, read from the registry names.yaml (the one source of them; the C++
header cubesat_adcs/bridge/names.h is generated from the same file).

    import adcs_names as names
    names.node.GYRO                  # "gyro"
    names.topic.GYRO                 # "sensors/gyro" (relative; names.absolute() adds the '/')
    names.topic['wheels']            # "sensors/wheels"
    names.service.INJECT_FAULT, names.frame.BODY, names.param.CONFIG_DIR
    names.REQUIRED_NODES, names.TICK_NODES, names.TOPIC_PUBLISHERS (topic, node pairs),
    names.EVENT_TOPIC_PUBLISHERS, names.PLANT_NAMESPACES, names.ONBOARD_NAMESPACES,
    names.TICK_QUEUE
    names.mode.SUN_POINTING          # 3 (msg/ModeStatus.msg MODE_SUN_POINTING)
    names.MODES                      # the mode names in number order
    names.POINTING_MODES             # numbers of mode_sets.pointing (with an attitude target)
    names.DETUMBLING_MODES           # numbers of mode_sets.detumbling

Modules:
  registry   -- Registry: names.yaml read and validated (RegistryError names the key).
  cpp_header -- the generator of names.h (run by CMake at build time).
"""

from .registry import REGISTRY_PATH, Registry, RegistryError, absolute

REGISTRY = Registry.load()

node = REGISTRY.node
topic = REGISTRY.topic
service = REGISTRY.service
frame = REGISTRY.frame
param = REGISTRY.param
mode = REGISTRY.mode
MODES = REGISTRY.MODES
POINTING_MODES = REGISTRY.POINTING_MODES
DETUMBLING_MODES = REGISTRY.DETUMBLING_MODES
for _set in ('pointing', 'detumbling'):  # the C++ header needs them too (cpp_header.py)
    if _set not in REGISTRY.mode_sets:
        raise RegistryError('%s: mode_sets.%s is missing' % (REGISTRY_PATH, _set))
REQUIRED_NODES = REGISTRY.REQUIRED_NODES
TICK_NODES = REGISTRY.TICK_NODES
TOPIC_PUBLISHERS = REGISTRY.TOPIC_PUBLISHERS
EVENT_TOPIC_PUBLISHERS = REGISTRY.EVENT_TOPIC_PUBLISHERS
PLANT_NAMESPACES = REGISTRY.PLANT_NAMESPACES
ONBOARD_NAMESPACES = REGISTRY.ONBOARD_NAMESPACES
TICK_QUEUE = REGISTRY.TICK_QUEUE

__all__ = ['REGISTRY_PATH', 'Registry', 'RegistryError', 'absolute', 'REGISTRY', 'node', 'topic',
           'service', 'frame', 'param', 'mode', 'MODES', 'POINTING_MODES',
           'DETUMBLING_MODES', 'REQUIRED_NODES', 'TICK_NODES',
           'TOPIC_PUBLISHERS', 'EVENT_TOPIC_PUBLISHERS', 'PLANT_NAMESPACES',
           'ONBOARD_NAMESPACES', 'TICK_QUEUE']
