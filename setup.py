# The Python packages of cubesat_adcs, installed by catkin_python_setup() (CMakeLists.txt):
# adcs_analysis (bags -> figures and metrics; launch helpers), adcs_campaign (Monte Carlo) and
# adcs_names (the graph's ROS names, read from the registry names.yaml installed beside it).
# Do not run it by hand; catkin puts the packages on the workspace's PYTHONPATH.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=['adcs_analysis', 'adcs_campaign', 'adcs_names'],
                                 package_dir={'': 'src'},
                                 package_data={'adcs_names': ['names.yaml']}))
