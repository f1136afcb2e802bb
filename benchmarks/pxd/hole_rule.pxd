# The map's hole rule as a cdef class (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed): part of
# the map's state, so of the browser's checkpoint copies and of pickles (the bit-for-bit check covers both).
cimport cython

cdef class HoleRule:
    cdef public double max_gap, sure
    cdef public Py_ssize_t readings, lost, run
    cdef public list open

    @cython.locals(run=cython.Py_ssize_t, gap=cython.double)
    cpdef bint echo(self, double x, double last)

    cpdef double sure_echoes(self, Py_ssize_t n)

    cpdef double rate(self)
