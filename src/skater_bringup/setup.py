# catkin_python_setup() of the ROS-free experiment/plot library
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["skater_bringup"], package_dir={"": "src"}))
