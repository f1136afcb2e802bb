/* The recorder's stretch kernel: one call does, for the ~20 sensing rows of one stretch, what
 * recorder.Recorder.record does in Python for them (meltran_viz/recorder.py, Recorder._record_native): the
 * swing sole's rows (swing.SwingPath.sample), the legs' reach bounds (leg_bounds.LegBounds.surely_reach's box
 * check, a twin of LegBounds._offsets_within), the sensor's readings (sensor.UltrasonicSensor.read_down for
 * an upright body's beams straight down, read_many's echo_ranges for a pitched body's, whose poses ``poses``
 * gives as robot.MeltranModel.sensor_poses) and eqs (7)-(10) (map_equations.level_points, detection_point and
 * absolute_point; ``points`` for a noisy sensor's readings, drawn in Python).
 *
 * Every number that leaves the kernel (the swing rows, the poses, the readings, the absolute points) is
 * computed with the IEEE operations of the Python/numpy code in its order (setup.py forbids fused
 * multiply-adds and reassociation; cos, sin and rint are libm's, as math.cos, math.sin and np.rint's exact
 * rounding), so it is the Python code's number, bit for bit. The reach bounds only decide whether the exact
 * IK is needed (a sound sufficient condition, like leg_bounds.py's): when they cannot say, or an input is
 * outside what the kernel mirrors (a NaN, a head at or below the lowest tread...), it returns None having
 * changed nothing the walk reads, and the Python code records the stretch.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#define MAX_PIECES 8 /* quintic pieces per profile the kernel takes (a swing half has 1 or 2) */

static PyObject *s_t0, *s_t1, *s_c; /* interned attribute names of quintic.Quintic */

/* ---- reading the arguments ----------------------------------------------------------------------------- */

/* A read-only float64 array of n rows (ndim 1) or n rows of `cols` (ndim 2), any strides. */
typedef struct {
    Py_buffer view;
    int held;
    Py_ssize_t n, s0, s1; /* rows, and the strides in bytes */
} Array;

static int get_array(PyObject *obj, int ndim, Py_ssize_t cols, Array *a, const char *name) {
    a->held = 0;
    if (PyObject_GetBuffer(obj, &a->view, PyBUF_STRIDES | PyBUF_FORMAT) < 0) return -1;
    a->held = 1;
    if (a->view.format == NULL || strcmp(a->view.format, "d") != 0 || a->view.itemsize != 8 ||
        a->view.ndim != ndim || (ndim == 2 && a->view.shape[1] != cols)) {
        PyErr_Format(PyExc_TypeError, "%s must be a float64 array of %d dimension(s)%s", name, ndim,
                     ndim == 2 ? " and 2 columns" : "");
        return -1;
    }
    a->n = a->view.shape[0];
    a->s0 = a->view.strides[0];
    a->s1 = ndim == 2 ? a->view.strides[1] : 0;
    return 0;
}

static inline double at(const Array *a, Py_ssize_t i, Py_ssize_t j) {
    return *(const double *)((const char *)a->view.buf + i * a->s0 + j * a->s1);
}

/* A writable C-contiguous float64 array of exactly `count` numbers. */
static int get_out(PyObject *obj, Py_ssize_t count, Py_buffer *view, int *held, const char *name) {
    *held = 0;
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | PyBUF_WRITABLE) < 0) return -1;
    *held = 1;
    if (view->format == NULL || strcmp(view->format, "d") != 0 || view->itemsize != 8 ||
        view->len != count * 8) {
        PyErr_Format(PyExc_ValueError, "%s must be a writable float64 array of %zd numbers", name, count);
        return -1;
    }
    return 0;
}

static inline int as_double(PyObject *o, double *out) {
    if (PyFloat_CheckExact(o)) {
        *out = PyFloat_AS_DOUBLE(o);
        return 0;
    }
    double v = PyFloat_AsDouble(o);
    if (v == -1.0 && PyErr_Occurred()) return -1;
    *out = v;
    return 0;
}

/* `count` floats from a tuple or list of exactly that many. */
static int get_floats(PyObject *obj, double *out, Py_ssize_t count, const char *name) {
    PyObject *seq = PySequence_Fast(obj, name);
    if (seq == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(seq) != count) {
        PyErr_Format(PyExc_ValueError, "%s must hold %zd floats", name, count);
        Py_DECREF(seq);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t i = 0; i < count; i++) {
        if (as_double(items[i], &out[i]) < 0) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return 0;
}

/* ---- the swing sole: quintic.Profile.position ---------------------------------------------------------- */

typedef struct {
    double t0, t1, c[6];
} Piece;

/* The pieces of one profile (a sequence of quintic.Quintic: t0, t1, c); 0, or 1 when there are more than
 * MAX_PIECES or their starts decrease (then the kernel leaves the stretch to Python), or -1 on an error. */
static int get_pieces(PyObject *obj, Piece *out, Py_ssize_t *count) {
    PyObject *seq = PySequence_Fast(obj, "the swing profile's pieces must be a sequence");
    if (seq == NULL) return -1;
    Py_ssize_t m = PySequence_Fast_GET_SIZE(seq);
    if (m < 1 || m > MAX_PIECES) {
        Py_DECREF(seq);
        if (m < 1) {
            PyErr_SetString(PyExc_ValueError, "a swing profile has at least one piece");
            return -1;
        }
        return 1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t k = 0; k < m; k++) {
        PyObject *t0 = PyObject_GetAttr(items[k], s_t0), *t1 = NULL, *c = NULL;
        int bad = t0 == NULL || (t1 = PyObject_GetAttr(items[k], s_t1)) == NULL ||
                  (c = PyObject_GetAttr(items[k], s_c)) == NULL || as_double(t0, &out[k].t0) < 0 ||
                  as_double(t1, &out[k].t1) < 0 || get_floats(c, out[k].c, 6, "a quintic's c") < 0;
        Py_XDECREF(t0);
        Py_XDECREF(t1);
        Py_XDECREF(c);
        if (bad) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    *count = m;
    for (Py_ssize_t k = 1; k < m; k++)
        if (!(out[k - 1].t0 <= out[k].t0)) return 1;
    return 0;
}

/* The position of a profile at time t: quintic.Profile.position (the piece is the last one starting at or
 * before t, else the first: Profile.state's searchsorted, position_sorted's cuts), its time clamped into
 * [t0, t1] (Quintic.position; no clamp changes a time inside) and quintic._horner's steps in its order. */
static double profile_at(const Piece *p, Py_ssize_t m, double t) {
    Py_ssize_t k = 0;
    for (Py_ssize_t j = 1; j < m; j++)
        if (p[j].t0 <= t) k = j;
    const Piece *q = &p[k];
    double tau = t < q->t0 ? q->t0 : t;
    tau = q->t1 < tau ? q->t1 : tau;
    tau -= q->t0;
    double v = tau * q->c[5];
    for (int i = 4; i >= 1; i--) {
        v += q->c[i];
        v *= tau;
    }
    return v + q->c[0];
}

/* ---- the legs' reach: a twin of leg_bounds.LegBounds._offsets_within --------------------------------- */

/* The model's numbers the bounds take (recorder.Recorder._legs): the thigh and shank l1, l2, the ankle's
 * height above the sole, the reach (min, max) hip-ankle distance, leg_ik._TOL, the (lower, upper) limits of
 * the hip, knee and ankle less/plus _TOL (LegIK._limits_alike), leg_bounds._ANGLE_MARGIN, _LENGTH_MARGIN. */
enum { L1, L2, ANKLE, REACH_LO, REACH_HI, TOL, H_LO, H_HI, K_LO, K_HI, A_LO, A_HI, MARGIN, LENGTH, N_LEGS };

/* (knee, alpha, beta) of a leg triangle with hip-ankle distance r: LegBounds._bounds_within's formulas (the
 * knee's cosine clamped into [-1, 1], NaN to -1). */
static void triangle(const double *L, double r, double *knee, double *alpha, double *beta) {
    double l1 = L[L1], l2 = L[L2];
    double c = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    c = c > -1.0 ? c : -1.0;
    *knee = acos(c < 1.0 ? c : 1.0);
    *alpha = atan2(l2 * sin(*knee), l1 + l2 * cos(*knee));
    *beta = *knee - *alpha;
}

/* Does every leg with hip-minus-sole offset in the box [x_lo, x_hi] x [z_lo, z_hi] (world, the sole's centre)
 * and a body pitch in [p_lo, p_hi] reach its ankle with every joint inside its limits? LegBounds.box_bounds
 * (sole (0, 0)), _bounds_of (no shift) and _bounds_within, in their order: True only if the exact check
 * (LegIK.configurations) says so for every such offset. The distances come from libm's hypot, which may
 * differ from Python's math.hypot in the last bit: _LENGTH_MARGIN (1e-10 m) covers far more. */
static int box_surely(const double *L, double x_lo, double x_hi, double z_lo, double z_hi, double p_lo,
                      double p_hi) {
    z_lo = z_lo - (0.0 + L[ANKLE]);
    z_hi = z_hi - (0.0 + L[ANKLE]);
    if (!(z_lo > 0.0 && x_lo <= x_hi && z_lo <= z_hi)) return 0; /* NaN too */
    double near = (x_lo <= 0.0 && 0.0 <= x_hi) ? 0.0 : (fabs(x_hi) < fabs(x_lo) ? fabs(x_hi) : fabs(x_lo));
    double far = fabs(x_hi) > fabs(x_lo) ? fabs(x_hi) : fabs(x_lo);
    double r_lo = hypot(near, z_lo), r_hi = hypot(far, z_hi);
    double ratio_lo = x_lo / (x_lo < 0.0 ? z_lo : z_hi), ratio_hi = x_hi / (x_hi < 0.0 ? z_hi : z_lo);
    double dq = (0.0 + L[LENGTH]) / z_lo;
    double q_lo = ratio_lo - dq - 1e-12 * fabs(ratio_lo), q_hi = ratio_hi + dq + 1e-12 * fabs(ratio_hi);
    double r_bent = r_lo - 0.0 - L[LENGTH], r_straight = r_hi + 0.0 + L[LENGTH];
    if (!(L[REACH_LO] - L[TOL] <= r_bent && r_straight <= L[REACH_HI] + L[TOL])) return 0;
    double knee_s, alpha_s, beta_s, knee_b, alpha_b, beta_b;
    triangle(L, r_straight, &knee_s, &alpha_s, &beta_s); /* the straightest leg: the smallest angles */
    triangle(L, r_bent, &knee_b, &alpha_b, &beta_b);     /* the most bent: the largest */
    double psi_lo = atan(q_lo), psi_hi = atan(q_hi), m = L[MARGIN];
    return L[H_LO] + m <= psi_lo - alpha_b - p_hi && psi_hi - alpha_s - p_lo <= L[H_HI] - m &&
           (L[K_LO] <= 0.0 || L[K_LO] + m <= knee_s) && (L[K_HI] >= M_PI || knee_b <= L[K_HI] - m) &&
           L[A_LO] + m <= -(psi_hi + beta_b) && -(psi_lo + beta_s) <= L[A_HI] - m;
}

/* reach_box(legs, x_lo, x_hi, z_lo, z_hi, p_lo, p_hi) -> bool: box_surely, for the tests (against LegBounds). */
static PyObject *reach_box(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double L[N_LEGS], b[6];
    if (nargs != 7) {
        PyErr_SetString(PyExc_TypeError, "reach_box(legs, x_lo, x_hi, z_lo, z_hi, p_lo, p_hi) takes 7 arguments");
        return NULL;
    }
    if (get_floats(args[0], L, N_LEGS, "legs") < 0) return NULL;
    for (int i = 0; i < 6; i++)
        if (as_double(args[1 + i], &b[i]) < 0) return NULL;
    return PyBool_FromLong(box_surely(L, b[0], b[1], b[2], b[3], b[4], b[5]));
}

/* ---- the sensor's poses of a pitched body: robot.MeltranModel.sensor_poses ------------------------------ */

/* poses(hip, pitch, geometry, origins_out, downs_out): MeltranModel.sensor_poses of a pitched body, bit for
 * bit: with c, s the cosine and sine of each pitch (libm's, as math.cos and math.sin) and geometry = (px, pz,
 * bx, bz) the head's offset and the beam in the hip frame (MeltranModel._sensor_in_hip, _beam_in_hip), each
 * origin is (hip x + c px + s pz, hip z - s px + c pz) and each beam (c bx + s bz, -s bx + c bz), written
 * (n, 2) C order. */
static PyObject *poses(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "poses(hip, pitch, geometry, origins_out, downs_out) takes 5 arguments");
        return NULL;
    }
    Array hip = {.held = 0}, pitch = {.held = 0};
    Py_buffer o_view, d_view;
    int o_held = 0, d_held = 0;
    double g[4];
    PyObject *result = NULL;
    if (get_array(args[0], 2, 2, &hip, "hip") < 0 || get_array(args[1], 1, 0, &pitch, "pitch") < 0) goto done;
    Py_ssize_t n = hip.n;
    if (pitch.n != n) {
        PyErr_SetString(PyExc_ValueError, "hip and pitch must have the same rows");
        goto done;
    }
    if (get_floats(args[2], g, 4, "geometry") < 0 || get_out(args[3], 2 * n, &o_view, &o_held, "origins_out") < 0 ||
        get_out(args[4], 2 * n, &d_view, &d_held, "downs_out") < 0)
        goto done;
    double *o = (double *)o_view.buf, *d = (double *)d_view.buf, px = g[0], pz = g[1], bx = g[2], bz = g[3];
    for (Py_ssize_t i = 0; i < n; i++) {
        double a = at(&pitch, i, 0), c = cos(a), s = sin(a);
        o[2 * i] = at(&hip, i, 0) + c * px + s * pz;
        o[2 * i + 1] = at(&hip, i, 1) - s * px + c * pz;
        d[2 * i] = c * bx + s * bz;
        d[2 * i + 1] = -s * bx + c * bz;
    }
    result = Py_NewRef(Py_None);
done:
    if (hip.held) PyBuffer_Release(&hip.view);
    if (pitch.held) PyBuffer_Release(&pitch.view);
    if (o_held) PyBuffer_Release(&o_view);
    if (d_held) PyBuffer_Release(&d_view);
    return result;
}

/* ---- the treads: sensor._Treads's sorted lists --------------------------------------------------------- */

typedef struct {
    PyObject *starts, *ends, *heights; /* PySequence_Fast of each (new references) */
    Py_ssize_t m;
    double z_low;
} Treads;

static inline double item(PyObject *seq, Py_ssize_t i, int *bad) {
    double v;
    if (as_double(PySequence_Fast_GET_ITEM(seq, i), &v) < 0) {
        *bad = 1;
        return 0.0;
    }
    return v;
}

/* bisect.bisect_right(seq, x) and bisect_left(seq, x) on a sorted sequence of floats. */
static Py_ssize_t bisect(PyObject *seq, Py_ssize_t m, double x, int right, int *bad) {
    Py_ssize_t lo = 0, hi = m;
    while (lo < hi) {
        Py_ssize_t mid = lo + (hi - lo) / 2;
        double v = item(seq, mid, bad);
        if (*bad) return 0;
        if (right ? x < v : !(v < x))
            hi = mid; /* bisect_right: x < a[mid]; bisect_left: not a[mid] < x */
        else
            lo = mid + 1;
    }
    return lo;
}

/* ---- the stretch --------------------------------------------------------------------------------------- */

/* A range as the sensor reports it (UltrasonicSensor.read_many, read_down): quantised to the resolution
 * (y / res, rint: to the nearest, ties to even, as np.rint; * res), NaN outside [range_min, range_max]. */
static inline double quantised(double y, double res, double r_min, double r_max) {
    y /= res;
    y = rint(y);
    y *= res;
    return (r_min <= y && y <= r_max) ? y : NAN;
}

/* The absolute point (x, z) of eqs (7)-(10) for a hip (hx, hz), a range y and the believed foothold f: with
 * ``turned``, map_equations.detection_point and absolute_point with theta the body's pitch; else
 * map_equations.level_points (theta 0): its short form unless ``general`` (S_x or S_y a zero: detection_point
 * and absolute_point with theta 0), where a range that is not finite takes eq (7)'s whole form. */
static inline void eq_point(double hx, double hz, double y, double theta, int turned, int general, const double *f,
                            double s_x, double s_y, double *x, double *z) {
    double fx = f[0], fz = f[1];
    if (turned) {
        *x = fx + ((hx - fx) + s_x - (s_y + y) * theta);
        *z = fz + ((hz - fz) - y - s_y - s_x * theta);
    } else if (general) {
        *x = fx + ((hx - fx) + s_x - (s_y + y) * 0.0);
        *z = fz + ((hz - fz) - y - s_y - s_x * 0.0);
    } else {
        *z = (hz - fz) - y - s_y + fz;
        *x = isfinite(y) ? (hx - fx) + s_x + fx : fx + (((hx - fx) + s_x) - (s_y + y) * 0.0);
    }
}

/* points(hip, pitch, y, foothold, offsets, turned) -> (xs, zs): eq_point for every row (offsets (S_x, S_y),
 * the sensor head from the hip; turned: theta the pitch, else 0), as lists: the readings of a noisy sensor,
 * drawn in Python between ``stretch`` and this. */
static PyObject *points(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 6) {
        PyErr_SetString(PyExc_TypeError, "points(hip, pitch, y, foothold, offsets, turned) takes 6 arguments");
        return NULL;
    }
    Array hip = {.held = 0}, pitch = {.held = 0}, y = {.held = 0};
    PyObject *result = NULL, *xs = NULL, *zs = NULL;
    double f[2], off[2];
    int turned = PyObject_IsTrue(args[5]);
    if (turned < 0 || get_array(args[0], 2, 2, &hip, "hip") < 0 || get_array(args[1], 1, 0, &pitch, "pitch") < 0 ||
        get_array(args[2], 1, 0, &y, "y") < 0 || get_floats(args[3], f, 2, "foothold") < 0 ||
        get_floats(args[4], off, 2, "offsets") < 0)
        goto done;
    Py_ssize_t n = hip.n;
    if (pitch.n != n || y.n != n) {
        PyErr_SetString(PyExc_ValueError, "hip, pitch and y must have the same rows");
        goto done;
    }
    xs = PyList_New(n);
    zs = PyList_New(n);
    if (xs == NULL || zs == NULL) goto done;
    int general = off[0] == 0.0 || off[1] == 0.0;
    for (Py_ssize_t i = 0; i < n; i++) {
        double x, z;
        eq_point(at(&hip, i, 0), at(&hip, i, 1), at(&y, i, 0), at(&pitch, i, 0), turned, general, f, off[0], off[1],
                 &x, &z);
        PyObject *a = PyFloat_FromDouble(x), *b = PyFloat_FromDouble(z);
        if (a) PyList_SET_ITEM(xs, i, a);
        if (b) PyList_SET_ITEM(zs, i, b);
        if (!a || !b) goto done;
    }
    result = PyTuple_Pack(2, xs, zs);
done:
    Py_XDECREF(xs);
    Py_XDECREF(zs);
    if (hip.held) PyBuffer_Release(&hip.view);
    if (pitch.held) PyBuffer_Release(&pitch.view);
    if (y.held) PyBuffer_Release(&y.view);
    return result;
}

/* The nearest echoing tread's range along each beam of a pitched body: UltrasonicSensor.echo_ranges (its
 * general form, beams of their own directions), then read_many's quantisation and range window, into y.
 * norms: the beams' lengths as math.hypot gives them (Python's own algorithm, not libm's: computed by the
 * caller). A beam is live when its tilt from the vertical is within max_incidence (cos_tilt >= cos_max) and
 * its head is above the lowest tread; the treads tried are those within the live footprints' bounds
 * (echo_ranges' bisections); a tread meets a beam when below its head and overlapping its footprint, the
 * ray's landing point +- half / cos_tilt; the range is drop / cos_tilt, the nearest of them (fmin); unless
 * ``exact``, quantised and windowed. Returns 0, or -1 on an error. */
static int tilted_ranges(const Array *o, const Array *d, PyObject *norms, const Treads *tr, const double *sense,
                         Py_ssize_t n, int exact, double *y) {
    double beam_half = sense[0], slack = sense[1], res = sense[2], r_min = sense[3], r_max = sense[4];
    double cos_max = sense[5];
    double lo = INFINITY, hi = -INFINITY;
    int bad = 0, any = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        double ox = at(o, i, 0), oz = at(o, i, 1), dx = at(d, i, 0), dz = at(d, i, 1);
        double norm = item(norms, i, &bad);
        if (bad) return -1;
        double cos_tilt = -dz / norm, drift = dx / norm / cos_tilt, half = beam_half / cos_tilt;
        y[i] = NAN;
        if (!(cos_tilt >= cos_max && tr->z_low < oz)) continue;
        any = 1;
        double reach = fabs(drift) * (oz - tr->z_low) + half, near = ox - reach, far = ox + reach;
        lo = near < lo ? near : lo; /* (Python's min and max of the live rows: no NaN among finite heads) */
        hi = far > hi ? far : hi;
    }
    if (!any || tr->m == 0) return 0; /* every reading NaN */
    Py_ssize_t first = bisect(tr->ends, tr->m, lo - slack, 1, &bad);
    Py_ssize_t last = bad ? 0 : bisect(tr->starts, tr->m, hi + slack, 0, &bad);
    if (bad) return -1;
    for (Py_ssize_t i = 0; i < n; i++) {
        double ox = at(o, i, 0), oz = at(o, i, 1), dx = at(d, i, 0), dz = at(d, i, 1);
        double norm = item(norms, i, &bad);
        double cos_tilt = -dz / norm, drift = dx / norm / cos_tilt, half = beam_half / cos_tilt, best = NAN;
        if (!(cos_tilt >= cos_max && tr->z_low < oz)) continue; /* (NaN) */
        for (Py_ssize_t k = first; k < last; k++) {
            double drop = oz - item(tr->heights, k, &bad);
            double start = item(tr->starts, k, &bad), end = item(tr->ends, k, &bad);
            if (bad) return -1;
            double centre = ox + drop * drift;
            if (drop > 0.0 && start < centre + half && end > centre - half) {
                double range = drop / cos_tilt;
                best = isnan(best) || range < best ? range : best;
            }
        }
        y[i] = exact ? best : quantised(best, res, r_min, r_max);
    }
    return 0;
}

/* stretch(t, hip, pitch, swing, support, swinging, legs, treads, sensing, foothold, swing_out, y_out, tilted,
 *         exact)
 *
 * t (n,), hip (n, 2), pitch (n,): the rows (recorder.Rows); swing: (x pieces, z pieces) of the swing path
 * (swing_out an (n, 2) array for its rows) or, with swing_out None, the standing swing sole (x, z); support:
 * the support sole (x, z); swinging: the swing sole's index in (left, right); legs: box_surely's numbers
 * (None: the caller has proved the legs reach every row, by the exact IK);
 * treads: (starts, ends, heights, z_low) of sensor._Treads; sensing: (half the beam's width, sensor._SLACK,
 * resolution, range_min, range_max, the cosine of max_incidence, the head's offset x, z from the hip of an
 * upright body (MeltranModel.upright_head), S_x, S_y); foothold: the believed support foothold (x, z); y_out
 * (n,): the readings; tilted: None, or for a pitched body (origins, downs, norms, corrected): its sensor
 * poses (``poses``), the beams' lengths (math.hypot) and whether eqs (7)-(8) take its pitch; exact: leave the
 * readings the exact ranges (UltrasonicSensor.echo_ranges, NaN: no echo) and make no points (a noisy sensor:
 * the caller draws its noise and dropouts, then asks ``points``).
 *
 * Returns (times, xs, zs): the rows' times and the absolute points' x and z as lists (None, None if exact),
 * having written the swing rows and the readings; "tilted" for a pitched body (some pitch not 0) when
 * ``tilted`` is None (ask again with it); "reach" when the reach bounds cannot say both legs reach every row
 * (the swing rows written: the caller may ask the exact IK, then again with legs None); or None, having
 * written nothing the caller reads, when a time, hip or pitch is not finite (or a time is -0.0), a profile has
 * more than MAX_PIECES pieces or decreasing starts, or (upright) read_down would not take the heads (none
 * below the lowest tread, or their box not finite).
 *
 * In the order of Recorder.record: the swing rows (Profile.position per time, as SwingPath.sample); the hips'
 * box and the offsets' boxes (LegBounds.surely_reach_over's extremes, slack 0 on the exact rows) and the
 * pitch's extremes, each through box_surely; the readings as UltrasonicSensor.read_down (upright: see below)
 * or read_many (pitched: tilted_ranges); eqs (7)-(10) as map_equations.level_points (upright, or the pitch not
 * corrected for) or detection_point and absolute_point with theta the pitch. */
static PyObject *stretch(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 14) {
        PyErr_SetString(PyExc_TypeError, "stretch() takes 14 arguments");
        return NULL;
    }
    int exact = PyObject_IsTrue(args[13]);
    if (exact < 0) return NULL;
    Array t = {.held = 0}, hip = {.held = 0}, pitch = {.held = 0}, origins = {.held = 0}, downs = {.held = 0};
    Py_buffer swing_view, y_view;
    int swing_held = 0, y_held = 0, bad = 0, corrected = 0;
    Treads tr = {NULL, NULL, NULL, 0, 0.0};
    PyObject *result = NULL, *times = NULL, *xs = NULL, *zs = NULL, *norms = NULL;
    Piece px[MAX_PIECES], pz[MAX_PIECES];
    Py_ssize_t mx = 0, mz = 0;
    double L[N_LEGS], sense[10], support[2], rest[2], foothold[2];
    int moving = args[10] != Py_None, tilted = args[12] != Py_None, bounded = args[6] != Py_None;

    if (get_array(args[0], 1, 0, &t, "t") < 0 || get_array(args[1], 2, 2, &hip, "hip") < 0 ||
        get_array(args[2], 1, 0, &pitch, "pitch") < 0)
        goto done;
    Py_ssize_t n = t.n;
    if (hip.n != n || pitch.n != n) {
        PyErr_SetString(PyExc_ValueError, "t, hip and pitch must have the same rows");
        goto done;
    }
    if (get_floats(args[4], support, 2, "support") < 0 || (bounded && get_floats(args[6], L, N_LEGS, "legs") < 0) ||
        get_floats(args[8], sense, 10, "sensing") < 0 || get_floats(args[9], foothold, 2, "foothold") < 0)
        goto done;
    long swinging = PyLong_AsLong(args[5]);
    if (swinging == -1 && PyErr_Occurred()) goto done;
    if (swinging != 0 && swinging != 1) {
        PyErr_SetString(PyExc_ValueError, "swinging must be 0 or 1");
        goto done;
    }
    if (get_out(args[11], n, &y_view, &y_held, "y_out") < 0) goto done;
    if (tilted) {
        PyObject *seq = PySequence_Fast(args[12], "tilted must be (origins, downs, norms, corrected)");
        if (seq == NULL) goto done;
        int failed = PySequence_Fast_GET_SIZE(seq) != 4;
        if (failed)
            PyErr_SetString(PyExc_ValueError, "tilted must be (origins, downs, norms, corrected)");
        else {
            PyObject **items = PySequence_Fast_ITEMS(seq);
            failed = get_array(items[0], 2, 2, &origins, "origins") < 0 ||
                     get_array(items[1], 2, 2, &downs, "downs") < 0 ||
                     (norms = PySequence_Fast(items[2], "norms must be a sequence")) == NULL ||
                     (corrected = PyObject_IsTrue(items[3])) < 0;
            if (!failed && (origins.n != n || downs.n != n || PySequence_Fast_GET_SIZE(norms) != n)) {
                PyErr_SetString(PyExc_ValueError, "origins, downs and norms must have the rows' length");
                failed = 1;
            }
        }
        Py_DECREF(seq);
        if (failed) goto done;
    }
    if (moving) {
        if (get_out(args[10], 2 * n, &swing_view, &swing_held, "swing_out") < 0) goto done;
        PyObject *seq = PySequence_Fast(args[3], "swing must be (x pieces, z pieces)");
        if (seq == NULL) goto done;
        int got = -1;
        if (PySequence_Fast_GET_SIZE(seq) != 2)
            PyErr_SetString(PyExc_ValueError, "swing must be (x pieces, z pieces)");
        else if ((got = get_pieces(PySequence_Fast_GET_ITEM(seq, 0), px, &mx)) == 0)
            got = get_pieces(PySequence_Fast_GET_ITEM(seq, 1), pz, &mz);
        Py_DECREF(seq);
        if (got < 0) goto done;
        if (got > 0) goto decline;
    } else if (get_floats(args[3], rest, 2, "swing (a standing sole)") < 0)
        goto done;
    {
        PyObject *seq = PySequence_Fast(args[7], "treads must be (starts, ends, heights, z_low)");
        if (seq == NULL) goto done;
        if (PySequence_Fast_GET_SIZE(seq) != 4) {
            PyErr_SetString(PyExc_ValueError, "treads must be (starts, ends, heights, z_low)");
            Py_DECREF(seq);
            goto done;
        }
        PyObject **items = PySequence_Fast_ITEMS(seq);
        tr.starts = PySequence_Fast(items[0], "the treads' starts must be a sequence");
        tr.ends = tr.starts ? PySequence_Fast(items[1], "the treads' ends must be a sequence") : NULL;
        tr.heights = tr.ends ? PySequence_Fast(items[2], "the treads' heights must be a sequence") : NULL;
        int failed = tr.heights == NULL || as_double(items[3], &tr.z_low) < 0;
        Py_DECREF(seq);
        if (failed) goto done;
        tr.m = PySequence_Fast_GET_SIZE(tr.starts);
        if (PySequence_Fast_GET_SIZE(tr.ends) != tr.m || PySequence_Fast_GET_SIZE(tr.heights) != tr.m) {
            PyErr_SetString(PyExc_ValueError, "the treads' starts, ends and heights must have the same length");
            goto done;
        }
    }

    /* the rows: finite, and upright (np.count_nonzero(pitch) == 0: -0.0 counts as 0) or not */
    if (n == 0) goto decline;
    int upright = 1;
    double p_lo = at(&pitch, 0, 0), p_hi = p_lo; /* leg_ik._extremes(pitch) (no NaN here) */
    for (Py_ssize_t i = 0; i < n; i++) {
        double ti = at(&t, i, 0), hx = at(&hip, i, 0), hz = at(&hip, i, 1), pi = at(&pitch, i, 0);
        if (!isfinite(ti) || (ti == 0.0 && signbit(ti)) || !isfinite(hx) || !isfinite(hz) || !isfinite(pi))
            goto decline;
        upright = upright && pi == 0.0;
        p_lo = pi < p_lo ? pi : p_lo;
        p_hi = pi > p_hi ? pi : p_hi;
    }
    if (upright)
        p_lo = p_hi = 0.0; /* (Recorder.record's tilt of an upright body) */
    else if (!tilted) {
        result = PyUnicode_InternFromString("tilted");
        goto done;
    }

    /* the swing sole's rows (SwingPath.sample: x and z as Profile.position), written (n, 2) C order */
    double *swing = moving ? (double *)swing_view.buf : NULL;
    for (Py_ssize_t i = 0; moving && i < n; i++) {
        double ti = at(&t, i, 0);
        swing[2 * i] = profile_at(px, mx, ti);
        swing[2 * i + 1] = profile_at(pz, mz, ti);
    }

    /* the reach: the hips' box, the hip-minus-sole offsets' box of each leg (left, right), box_surely */
    double x_min = at(&hip, 0, 0), x_max = x_min, z_min = at(&hip, 0, 1), z_max = z_min;
    double o_x_lo = INFINITY, o_x_hi = -INFINITY, o_z_lo = INFINITY, o_z_hi = -INFINITY;
    for (Py_ssize_t i = 0; i < n; i++) {
        double hx = at(&hip, i, 0), hz = at(&hip, i, 1);
        x_min = hx < x_min ? hx : x_min;
        x_max = hx > x_max ? hx : x_max;
        z_min = hz < z_min ? hz : z_min;
        z_max = hz > z_max ? hz : z_max;
        if (moving) {
            double dx = hx - swing[2 * i], dz = hz - swing[2 * i + 1];
            o_x_lo = dx < o_x_lo ? dx : o_x_lo;
            o_x_hi = dx > o_x_hi ? dx : o_x_hi;
            o_z_lo = dz < o_z_lo ? dz : o_z_lo;
            o_z_hi = dz > o_z_hi ? dz : o_z_hi;
        }
    }
    for (int leg = 0; bounded && leg < 2; leg++) {
        int sure;
        if (leg == swinging && moving)
            sure = box_surely(L, o_x_lo, o_x_hi, o_z_lo, o_z_hi, p_lo, p_hi);
        else {
            const double *sole = leg == swinging ? rest : support;
            sure = box_surely(L, x_min - sole[0], x_max - sole[0], z_min - sole[1], z_max - sole[1], p_lo, p_hi);
        }
        if (!sure) {
            result = PyUnicode_InternFromString("reach");
            goto done;
        }
    }

    double *y = (double *)y_view.buf;
    double half = sense[0], slack = sense[1], res = sense[2], r_min = sense[3], r_max = sense[4];
    double head_x = sense[6], head_z = sense[7], s_x = sense[8], s_y = sense[9];
    if (!upright) {
        if (tilted_ranges(&origins, &downs, norms, &tr, sense, n, exact, y) < 0) goto done;
    } else {
        /* the readings: UltrasonicSensor.read_down on heads at hip + head, beams straight down. A tread
         * echoes for a head when it lies below it (drop > 0) and overlaps its footprint, head x +- half; the
         * reading is the nearest such drop (read_down's "top" tread is one of those for every head, its
         * "others" are tried on each: the same minimum), quantised unless ``exact`` (then the exact ranges
         * of echo_ranges' beams along one direction, ``_along``: the same drops). Only treads within the
         * heads' footprints' bounds (read_down's and _along's bisections) can echo. */
        double bx_min = x_min + head_x, bx_max = x_max + head_x, bz_min = z_min + head_z, bz_max = z_max + head_z;
        if (!isfinite(bz_min + bz_max + bx_min + bx_max) || !(tr.z_low < bz_min)) goto decline;
        Py_ssize_t first = bisect(tr.ends, tr.m, bx_min - half - slack, 1, &bad);
        Py_ssize_t last = bad ? 0 : bisect(tr.starts, tr.m, bx_max + half + slack, 0, &bad);
        if (bad) goto done;
        for (Py_ssize_t i = 0; i < n; i++) {
            double ox = at(&hip, i, 0) + head_x, oz = at(&hip, i, 1) + head_z, best = NAN;
            double near = ox - half, far = ox + half;
            for (Py_ssize_t k = first; k < last; k++) {
                double drop = oz - item(tr.heights, k, &bad);
                double start = item(tr.starts, k, &bad), end = item(tr.ends, k, &bad);
                if (bad) goto done;
                if (drop > 0.0 && start < far && end > near && (isnan(best) || drop < best)) best = drop;
            }
            y[i] = exact ? best : quantised(best, res, r_min, r_max);
        }
    }

    /* eqs (7)-(10): detection_point and absolute_point with theta the pitch (a pitched body, corrected for);
     * else map_equations.level_points (its short form when S_x, S_y are not zeros, detection_point and
     * absolute_point with theta 0 otherwise) */
    times = PyList_New(n);
    if (times == NULL) goto done;
    if (exact) {
        for (Py_ssize_t i = 0; i < n; i++) {
            PyObject *a = PyFloat_FromDouble(at(&t, i, 0));
            if (a == NULL) goto done;
            PyList_SET_ITEM(times, i, a);
        }
        result = PyTuple_Pack(3, times, Py_None, Py_None);
        goto done;
    }
    xs = PyList_New(n);
    zs = PyList_New(n);
    if (xs == NULL || zs == NULL) goto done;
    int general = s_x == 0.0 || s_y == 0.0, turned = !upright && corrected;
    for (Py_ssize_t i = 0; i < n; i++) {
        double x, z;
        eq_point(at(&hip, i, 0), at(&hip, i, 1), y[i], at(&pitch, i, 0), turned, general, foothold, s_x, s_y, &x, &z);
        PyObject *a = PyFloat_FromDouble(at(&t, i, 0)), *b = PyFloat_FromDouble(x), *c = PyFloat_FromDouble(z);
        if (a) PyList_SET_ITEM(times, i, a);
        if (b) PyList_SET_ITEM(xs, i, b);
        if (c) PyList_SET_ITEM(zs, i, c);
        if (!a || !b || !c) goto done;
    }
    result = PyTuple_Pack(3, times, xs, zs);
    goto done;

decline:
    result = Py_NewRef(Py_None);
done:
    Py_XDECREF(times);
    Py_XDECREF(xs);
    Py_XDECREF(zs);
    Py_XDECREF(norms);
    Py_XDECREF(tr.starts);
    Py_XDECREF(tr.ends);
    Py_XDECREF(tr.heights);
    if (t.held) PyBuffer_Release(&t.view);
    if (hip.held) PyBuffer_Release(&hip.view);
    if (pitch.held) PyBuffer_Release(&pitch.view);
    if (origins.held) PyBuffer_Release(&origins.view);
    if (downs.held) PyBuffer_Release(&downs.view);
    if (swing_held) PyBuffer_Release(&swing_view);
    if (y_held) PyBuffer_Release(&y_view);
    return result;
}

static PyMethodDef methods[] = {
    {"stretch", (PyCFunction)(void (*)(void))stretch, METH_FASTCALL,
     "One stretch of rows: swing rows, reach bounds, readings, eqs (7)-(10); False or None: see the source."},
    {"points", (PyCFunction)(void (*)(void))points, METH_FASTCALL,
     "Eqs (7)-(10) of every row (map_equations.level_points or detection_point), as lists."},
    {"poses", (PyCFunction)(void (*)(void))poses, METH_FASTCALL,
     "The sensor poses of a pitched body (MeltranModel.sensor_poses), into two (n, 2) arrays."},
    {"reach_box", (PyCFunction)(void (*)(void))reach_box, METH_FASTCALL,
     "The reach bounds' box check (a twin of LegBounds._offsets_within)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_c_recorder",
                                    "The recorder's stretch kernel (meltran_viz/recorder.py).", -1, methods};

PyMODINIT_FUNC PyInit__c_recorder(void) {
    s_t0 = PyUnicode_InternFromString("t0");
    s_t1 = PyUnicode_InternFromString("t1");
    s_c = PyUnicode_InternFromString("c");
    if (s_t0 == NULL || s_t1 == NULL || s_c == NULL) return NULL;
    return PyModule_Create(&module);
}
