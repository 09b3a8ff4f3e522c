"""UR5 kinematics from URDF, an FCL collision world and a CHOMP trajectory optimiser, with the planner node.

The planner's numpy work is many small matrix products, which OpenBLAS's thread pool makes
slower (and noisier) on a small machine: one BLAS thread unless the user chose otherwise. This
only takes effect when chomp_lite is imported before numpy (the node, the benchmark).
"""
import os as _os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")
