## ! DO NOT MANUALLY INVOKE THIS setup.py, USE CATKIN INSTEAD
# Lets catkin put src/bi_cli on the Python path of the devel space (catkin_python_setup).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["bi_cli"], package_dir={"": "src"}))
