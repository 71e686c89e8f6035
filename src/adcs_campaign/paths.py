"""Where the project's files are: the default configuration and the adcs_sim executable.

The source tree (src/adcs_campaign -> the repository root) comes first, then the installed
package through rospkg/catkin, so a campaign run from a clone uses that clone's build.
"""

import os

from .errors import CampaignError

SOURCE_ROOT = os.path.normpath(
    os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..'))
SIM_RELATIVE = os.path.join('lib', 'cubesat_adcs', 'adcs_sim')


def _package_path():
    """The cubesat_adcs package directory through rospkg, or None."""
    try:
        import rospkg
        return rospkg.RosPack().get_path('cubesat_adcs')
    except Exception:  # rospkg missing or the package not on ROS_PACKAGE_PATH
        return None


def default_config_dir():
    """<repository>/config in the source tree, else the installed package's config/."""
    here = os.path.join(SOURCE_ROOT, 'config')
    if os.path.isfile(os.path.join(here, 'mission.yaml')):
        return here
    pkg = _package_path()
    if pkg and os.path.isdir(os.path.join(pkg, 'config')):
        return os.path.join(pkg, 'config')
    return here


def _sim_candidates():
    yield os.path.join(SOURCE_ROOT, 'catkin_ws', 'devel', SIM_RELATIVE)
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        for path in find_in_workspaces(['libexec'], 'cubesat_adcs', 'adcs_sim'):
            yield path
    except Exception:  # catkin's Python package missing: the prefixes below
        pass
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            yield os.path.join(prefix, SIM_RELATIVE)
    pkg = _package_path()
    if pkg:  # <ws>/src/cubesat_adcs -> <ws>/devel/lib/cubesat_adcs/adcs_sim
        yield os.path.normpath(os.path.join(pkg, '..', '..', 'devel', SIM_RELATIVE))


def _is_executable(path):
    return os.path.isfile(path) and os.access(path, os.X_OK)


def find_adcs_sim(explicit=None):
    """The absolute path of adcs_sim: `explicit` (--adcs-sim), $ADCS_SIM, else the catkin
    devel space next to the repository, catkin's workspaces, rospkg. CampaignError if none."""
    if explicit:
        if not _is_executable(explicit):
            raise CampaignError('--adcs-sim: %s is not an executable file' % explicit)
        return os.path.abspath(explicit)
    if os.environ.get('ADCS_SIM'):
        path = os.environ['ADCS_SIM']
        if not _is_executable(path):
            raise CampaignError('$ADCS_SIM: %s is not an executable file' % path)
        return os.path.abspath(path)
    tried = []
    for path in _sim_candidates():
        if _is_executable(path):
            return os.path.abspath(path)
        tried.append(path)
    raise CampaignError('adcs_sim not found (tried %s); build it with `make build` or pass '
                        '--adcs-sim PATH' % ', '.join(dict.fromkeys(tried)))
