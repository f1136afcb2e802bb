# The map's sorted points as a cdef class (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed): part
# of the map's state (its own __deepcopy__ makes the checkpoints' copies; the bit-for-bit check covers them).
cimport cython

cdef class SortedPoints:
    cdef public list _chunks_x, _chunks_z, _x, _z
    cdef public double bound
    cdef public object _flat

    @cython.locals(i=cython.Py_ssize_t)
    cpdef bint insert(self, double x, double z)

    @cython.locals(p=cython.Py_ssize_t, lo=cython.double)
    cpdef bint insert_many(self, list xl, list zl)

    cpdef bint may_freeze(self, double upto)

    cpdef freeze(self, double upto)

    cpdef tuple read(self, double lo)
    # (height_near stays a def: Cython compiles no closure, its lambda, inside a cpdef method)
