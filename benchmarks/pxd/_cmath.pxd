# The C library's functions that Python's own math module calls for these names (CPython 3.11 mathmodule.c:
# math.cosh is libc's cosh, ...), so the same bits; cimported "as math" by a module's .pxd, it stands for the
# module's ``import math`` in the compiled copy (benchmarks/compiled_modules.py). Not here: hypot (Python has its
# own), and the errors: Python raises ValueError or OverflowError where C returns NaN or inf (the walk's
# arguments stay inside every domain: compiled_modules.py's bit-for-bit check).
cdef extern from "math.h" nogil:
    double cosh(double x)
    double sinh(double x)
    double atanh(double x)
    double acos(double x)
    double atan(double x)
    double atan2(double y, double x)
    double sin(double x)
    double cos(double x)
    bint isfinite(double x)
    const double inf "INFINITY"
    const double nan "NAN"
