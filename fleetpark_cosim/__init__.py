"""fleetpark-cosim: autonomous fleet parking co-simulated with SUMO."""

import os as _os

# One thread per numerical library (OpenBLAS, OpenMP, MKL) unless the user chose otherwise, set
# before numpy or CasADi load them: runs go parallel as processes (one SUMO each), and IPOPT's
# small systems only lose time to threads (a stalled 2L run with re-plans: 82 s -> 40 s on 2 cores).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")

__version__ = "0.1.0"
