# Lets catkin put src/ur5_virtual_obstacle on the Python path of the devel space (catkin_python_setup).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["ur5_virtual_obstacle"], package_dir={"": "src"}))
