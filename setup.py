# Installs the product's Python package src/rgbd_people_tracking (the person follower) through
# catkin_python_setup(); do not run directly. The test and measurement tooling is a separate package,
# test/tooling/rgbd_people_tracking_tooling, installed only with -DINSTALL_TOOLING=ON (CMakeLists.txt).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['rgbd_people_tracking', 'rgbd_people_tracking.follower'],
    package_dir={'': 'src'},
))
