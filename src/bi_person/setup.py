## ! DO NOT MANUALLY INVOKE THIS setup.py, USE CATKIN INSTEAD
# Lets catkin put src/bi_person on the Python path of the devel space (catkin_python_setup).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["bi_person"], package_dir={"": "src"}))
