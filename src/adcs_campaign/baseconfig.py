"""The base configuration of a campaign: a snapshot of a config directory.

Every run's configuration directory is this snapshot plus one overrides file. The snapshot
(file name -> bytes, with its SHA-256) is stored in the campaign database, so `report`,
`rerun` and `--resume` use the configuration the campaign started with even if config/ has
changed since. `flat` holds the leaves the way adcs_sim reads them (every top-level *.yaml
in name order, keys joined with '/', a later file replacing a leaf), for the nominal values
of the dispersed parameters.
"""

import hashlib
import os

import yaml

from .errors import CampaignError

OVERRIDES_FILE = 'zz_campaign_overrides.yaml'  # sorts after every base file
SKIP_DIRS = ('campaigns',)  # campaign specs live in config/campaigns; adcs_sim ignores them
MAX_FILE_BYTES = 20 * 1024 * 1024


def _parse_scalar(text):
    """A YAML scalar as adcs_sim reads it: a number if it parses fully, true/false, else text."""
    try:
        return float(text)
    except ValueError:
        pass
    if text in ('true', 'false'):
        return text == 'true'
    return text


def _flatten(node, key, out):
    if isinstance(node, dict):
        for k, v in node.items():
            _flatten(v, '%s/%s' % (key, k) if key else str(k), out)
    elif isinstance(node, list):
        out[key] = [_parse_scalar(x) if isinstance(x, str) else x for x in node]
    else:
        out[key] = _parse_scalar(node) if isinstance(node, str) else node


def flatten_yaml_text(text, name):
    try:
        doc = yaml.load(text, Loader=yaml.BaseLoader)  # every scalar as text, like yaml-cpp
    except yaml.YAMLError as e:
        raise CampaignError('%s: YAML syntax error: %s' % (name, e))
    if not isinstance(doc, dict):
        raise CampaignError('%s: the top level must be a map' % name)
    out = {}
    _flatten(doc, '', out)
    return out


def side_view(flat, side):
    """The leaves one side reads: everything outside plant/ and onboard/, then its overrides."""
    view = {k: v for k, v in flat.items()
            if not (k.startswith('plant/') or k.startswith('onboard/'))}
    prefix = side + '/'
    view.update({k[len(prefix):]: v for k, v in flat.items() if k.startswith(prefix)})
    return view


class BaseConfig(object):
    """files: {relative path: bytes}; sha256 over names and contents; flat: the leaves."""

    def __init__(self, files):
        self.files = dict(sorted(files.items()))
        h = hashlib.sha256()
        for name, data in self.files.items():
            h.update(name.encode() + b'\0' + hashlib.sha256(data).digest())
        self.sha256 = h.hexdigest()
        yamls = sorted(n for n in self.files if '/' not in n and n.endswith('.yaml'))
        if not yamls:
            raise CampaignError('base configuration: no *.yaml files')
        self.flat = {}
        for name in yamls:
            self.flat.update(flatten_yaml_text(self.files[name].decode('utf-8'), name))
        self.plant = side_view(self.flat, 'plant')
        self.onboard = side_view(self.flat, 'onboard')

    @classmethod
    def from_directory(cls, directory):
        if not os.path.isfile(os.path.join(directory, 'mission.yaml')):
            raise CampaignError('mission.config_dir: %s is not a cubesat_adcs configuration '
                                'directory (no mission.yaml)' % directory)
        files = {}
        for root, dirs, names in os.walk(directory):
            rel_root = os.path.relpath(root, directory)
            dirs[:] = sorted(d for d in dirs if not d.startswith('.')
                             and not (rel_root == '.' and d in SKIP_DIRS))
            for n in names:
                if n.startswith('.') or n == OVERRIDES_FILE:
                    continue
                path = os.path.join(root, n)
                if os.path.getsize(path) > MAX_FILE_BYTES:
                    raise CampaignError('%s: larger than %d bytes; not a configuration file'
                                        % (path, MAX_FILE_BYTES))
                with open(path, 'rb') as f:
                    files[os.path.normpath(os.path.join(rel_root, n))] = f.read()
        return cls(files)

    def materialize(self, dest):
        """Write the files under dest (created)."""
        for name, data in self.files.items():
            path = os.path.join(dest, name)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, 'wb') as f:
                f.write(data)

    def names(self, parent):
        """Sorted names of the child maps of `parent` (e.g. the jets under actuators/jets)."""
        prefix = parent + '/'
        out = set()
        for k in self.plant:
            if k.startswith(prefix):
                rest = k[len(prefix):].split('/')
                if len(rest) >= 2:
                    out.add(rest[0])
        return sorted(out)

