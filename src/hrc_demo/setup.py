# Lets catkin put src/hrc_demo on the Python path of the devel space (catkin_python_setup).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["hrc_demo"], package_dir={"": "src"}))
