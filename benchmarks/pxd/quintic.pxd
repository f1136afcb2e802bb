# C types for quintic.py's float helpers (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed).
# Quintic (a frozen slotted dataclass) and Profile stay Python classes: a .pxd types no method of those.
cimport cython

cpdef double minimum_jerk(double s)

@cython.locals(t0=cython.double, t1=cython.double)
cpdef _piece_position(q, t, list times, Py_ssize_t lo, Py_ssize_t hi)
