# C types for map_batch.py's run scan (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed)
cimport cython
from meltran_viz cimport _cmath as math

@cython.locals(tl=list, xl=list, zl=list, n=cython.Py_ssize_t, i=cython.Py_ssize_t, j=cython.Py_ssize_t,
               x=cython.double, whole=cython.bint)
cpdef add_readings(gm, ts, xs, zs, observer=*)

@cython.locals(x=cython.double, px=cython.double, s=cython.double, e=cython.double, z3=cython.double,
               z2=cython.double, z1=cython.double, z=cython.double, sure=cython.double, top_dy=cython.double,
               top_jump=cython.double, r=cython.double, low_gap=cython.double, low_dy=cython.double,
               low_jump=cython.double, diff=cython.double, dy=cython.double, quiet=cython.bint,
               moves=cython.bint, flagged=cython.bint, next_alone=cython.bint, peeked=cython.bint,
               j=cython.Py_ssize_t, n=cython.Py_ssize_t, at=cython.Py_ssize_t, watch=cython.Py_ssize_t,
               ends=list, dys=list, diffs=list)
cpdef run_end(gm, Py_ssize_t i, xs, zs)

@cython.locals(total=cython.Py_ssize_t, over=cython.Py_ssize_t, n=cython.Py_ssize_t)
cpdef bint _surely_quiet_after(noise, list diffs, double floor)

@cython.locals(r=cython.double, c0=cython.double, x=cython.double, p=cython.double, q=cython.double,
               k=cython.Py_ssize_t)
cpdef tuple frontier_limit(gm, double s, double e)

@cython.locals(n=cython.Py_ssize_t, r=cython.double, a=cython.double, b=cython.double, grew=cython.bint,
               moves=cython.bint, done=cython.Py_ssize_t)
cpdef take_run(gm, list ts, list xl, list zl, plan)
