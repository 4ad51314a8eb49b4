import os

# Many tiny solves: keep BLAS to one thread so that they do not fight over 2 cores.
for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(variable, "1")
