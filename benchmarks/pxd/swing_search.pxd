# C types for swing_search.py's candidate checks (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed):
# _Search and _Heights become cdef classes with typed attributes (no __dict__: they had __slots__ already). The
# module's math stays Python's: its math.hypot is not the C library's hypot (Python has its own).
cimport cython

cdef double _TOUCH, _EPS, _REL
cdef Py_ssize_t _SAMPLES

cdef class _Search:
    cdef public object ground, reach, xs, run, _times, _need, _hip, _boxes, _usable
    cdef public double t0, t1, above, margin, foothold, d

    cpdef bint fits(self, x, heights)

    @cython.locals(eps=cython.double, x_lo=cython.double, x_hi=cython.double, z_lo=cython.double,
                   z_hi=cython.double, hx_lo=cython.double, hx_hi=cython.double, hz_lo=cython.double,
                   hz_hi=cython.double, dx_lo=cython.double, dx_hi=cython.double, dz_lo=cython.double,
                   dz_hi=cython.double, nx=cython.double, fx=cython.double, near=cython.double, far=cython.double,
                   q_lo=cython.double, q_hi=cython.double)
    cpdef _offsets(self, tuple sole, tuple hips)

    @cython.locals(t0=cython.double, step=cython.double, d=cython.double, t=cython.double, top=cython.double,
                   i=cython.Py_ssize_t, j=cython.Py_ssize_t, lo=cython.Py_ssize_t, hi=cython.Py_ssize_t)
    cpdef bint _fails_somewhere(self, x, z)

    @cython.locals(t0=cython.double, t1=cython.double, step=cython.double)
    cpdef bint _bounded(self)

    cpdef _hip_box(self, double a, double b)

    @cython.locals(d=cython.double, top=cython.double, i=cython.Py_ssize_t, j=cython.Py_ssize_t,
                   lo=cython.Py_ssize_t, hi=cython.Py_ssize_t)
    cpdef bint _box_clears(self, double x_lo, double x_hi, double z_lo)

cdef class _Heights:
    cdef public object search, z, _samples, _dz, _hulls

    cpdef hull(self, double a, double b)
