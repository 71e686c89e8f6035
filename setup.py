# The Python packages of cubesat_adcs, installed by catkin_python_setup() (CMakeLists.txt):
# adcs_analysis (bags -> figures and metrics; launch helpers) and adcs_campaign (Monte Carlo).
# Do not run it by hand; catkin puts the packages on the workspace's PYTHONPATH.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=['adcs_analysis', 'adcs_campaign'], package_dir={'': 'src'}))
