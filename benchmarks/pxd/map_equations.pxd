# C types for map_equations.py's scalar equations (an augmenting .pxd: benchmarks/compiled_modules.py, cython-typed)
cimport cython
from meltran_viz cimport _cmath as math

@cython.locals(fx=cython.double, fz=cython.double)
cpdef tuple level_points(foothold, hip, y_sens, double s_x, double s_y)

cpdef double step_indicator_of(double y_i, double y_i1, double y_i2, double y_i3)

cpdef tuple inhibited_area(double x_p, double d)

cpdef tuple inhibited_band(double lo, double hi, double r)
