# C types for swing_bounds.py's pure-float bounds (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed)
cimport cython
from meltran_viz cimport _cmath as math

cdef double _EPS, _REL, _LIMIT

@cython.locals(c0=cython.double, c1=cython.double, c2=cython.double, c3=cython.double, c4=cython.double,
               c5=cython.double, e=cython.double, h=cython.double, h2=cython.double, a1=cython.double,
               a2=cython.double, a3=cython.double, a4=cython.double, a5=cython.double)
cpdef tuple poly_hull(tuple c, double u, double v, double size)

@cython.locals(size=cython.double, big=cython.double, c0=cython.double, c1=cython.double, c2=cython.double,
               c3=cython.double, c4=cython.double, c5=cython.double)
cpdef double piece_size(q)

@cython.locals(lo=cython.double, hi=cython.double, start=cython.double, end=cython.double, left=cython.double,
               right=cython.double, t0=cython.double, t1=cython.double, u=cython.double, v=cython.double,
               size=cython.double, slack=cython.double, p_lo=cython.double, p_hi=cython.double,
               i=cython.Py_ssize_t, n=cython.Py_ssize_t)
cpdef tuple profile_hull(pieces, double a, double b)

@cython.locals(ta=cython.double, tb=cython.double, big=cython.double, xa=cython.double, xb=cython.double,
               lo=cython.double, hi=cython.double, turn=cython.double, xt=cython.double, e=cython.double)
cpdef tuple lipm_range(double x0, double c, double s, tuple tau)

@cython.locals(za=cython.double, zb=cython.double, e=cython.double)
cpdef tuple line_range(tuple a, double slope, tuple x)

@cython.locals(t0=cython.double, t1=cython.double, m=cython.double, tau=cython.double, c0=cython.double,
               c1=cython.double, c2=cython.double, c3=cython.double, c4=cython.double, c5=cython.double,
               value=cython.double)
cpdef object value_at(pieces, double t)
