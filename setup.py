# Installs the Python package src/rgbd_people_tracking through catkin_python_setup(); do not run directly.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['rgbd_people_tracking', 'rgbd_people_tracking.architecture', 'rgbd_people_tracking.follower',
              'rgbd_people_tracking.harness'],
    package_dir={'': 'src'},
))
