/* The event loop's hot arithmetic: the point-mass plant's anchors and stretches (point_mass._Anchor,
 * PointMassPlant._from_anchor), the hip at the samples (plant.Motion.hips), the event ticks (plant.first_tick)
 * and the paper planner's foothold selection (planner.select_footholds).
 *
 * Every function performs the IEEE double operations of the Python/numpy code it mirrors, in the same order
 * (setup.py compiles without fused multiply-adds and without reassociation), so the numbers are bit for bit
 * those of the Python fallback; tests/test_plant_kernels.py and tests/test_planner_kernel.py run both paths and
 * compare them with ==. Arrays come in through the buffer protocol (format "d"); a wrong length, type or format
 * raises (hips and first_tick hand the cases they do not take back to the Python code instead).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

#if defined(_MSC_VER) && !defined(restrict)
#define restrict __restrict /* MSVC's C before /std:c11 */
#endif

#define STATE 5 /* z = (x, v, I, x_ref, v_ref): closed_loop's state */
#define BODY 5  /* the table's rows an anchor applies: x, v after a tick, its u, x_ref, v_ref at its start */
#define ROWS 7  /* an anchor's block: those five, |x_ref - x|, t (point_mass._ROWS) */

/* A float argument as a C double (a Python float, or anything with __float__); -1 (an exception set) if not. */
static int as_double(PyObject *o, double *out) {
    if (PyFloat_CheckExact(o)) {
        *out = PyFloat_AS_DOUBLE(o);
        return 0;
    }
    *out = PyFloat_AsDouble(o);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

/* A buffer of doubles: C-contiguous (``strided`` 0) or any 1-D strides (``strided`` 1), ``writable`` or not. */
static int get_doubles(PyObject *o, Py_buffer *view, int writable, int strided, const char *what) {
    int flags = PyBUF_FORMAT | (strided ? PyBUF_STRIDES : PyBUF_C_CONTIGUOUS) | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(o, view, flags) < 0) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s must be a %sfloat64 array", what,
                     writable ? "writable " : (strided ? "" : "C-contiguous "));
        return -1;
    }
    if (view->itemsize != sizeof(double) || view->format == NULL || strcmp(view->format, "d") != 0 ||
        (strided && view->ndim != 1)) {
        PyErr_Format(PyExc_TypeError, "%s must be a %sfloat64 array", what, strided ? "1-D " : "");
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* The i-th double of a 1-D buffer from get_doubles (any stride). */
static inline double at(const Py_buffer *v, Py_ssize_t i) {
    const Py_ssize_t stride = v->strides != NULL ? v->strides[0] : (Py_ssize_t)sizeof(double);
    return *(const double *)((const char *)v->buf + i * stride);
}

/* The 5 floats of a state z (a list or tuple) into c[0..4]. */
static int state_of(PyObject *o, double *c) {
    PyObject *seq = PySequence_Fast(o, "z must be a list or tuple of 5 floats");
    if (seq == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(seq) != STATE) {
        PyErr_SetString(PyExc_ValueError, "z must have 5 floats (x, v, I, x_ref, v_ref)");
        Py_DECREF(seq);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (int i = 0; i < STATE; i++) {
        if (as_double(items[i], &c[i]) < 0) {
            Py_DECREF(seq);
            return -1;
        }
    }
    Py_DECREF(seq);
    return 0;
}

/* The ticks j < n with |row[j]| > limit (``absolute``: the torques) or row[j] > limit (the errors), as a list of
 * ints, in order (np.flatnonzero(...).tolist()); an empty list unless ``any`` (the Python code looks only where a
 * maximum says there is one). */
static PyObject *ticks_where(const double *row, Py_ssize_t n, double limit, int absolute, int any) {
    PyObject *out = PyList_New(0);
    if (out == NULL || !any) return out;
    for (Py_ssize_t j = 0; j < n; j++) {
        const double value = absolute ? fabs(row[j]) : row[j];
        if (value > limit) {
            PyObject *k = PyLong_FromSsize_t(j);
            if (k == NULL || PyList_Append(out, k) < 0) {
                Py_XDECREF(k);
                Py_DECREF(out);
                return NULL;
            }
            Py_DECREF(k);
        }
    }
    return out;
}

/* Row r of point_mass._apply for the ticks j < size: out[j] = sum_i table[i, r, j] z[i], as numpy sums it there
 * (out = table[0] z0, then out += table[i] z[i] for i = 1..4: each product rounded, then each sum, left to right). */
static inline void apply_row(const double *restrict table, Py_ssize_t chunk, int r, const double *restrict z,
                      Py_ssize_t size, double *restrict out) {
    const double *restrict t0 = table + (0 * BODY + r) * chunk, *restrict t1 = table + (1 * BODY + r) * chunk,
                           *restrict t2 = table + (2 * BODY + r) * chunk, *restrict t3 = table + (3 * BODY + r) * chunk,
                           *restrict t4 = table + (4 * BODY + r) * chunk;
    const double z0 = z[0], z1 = z[1], z2 = z[2], z3 = z[3], z4 = z[4];
    for (Py_ssize_t j = 0; j < size; j++) out[j] = (((t0[j] * z0 + t1[j] * z1) + t2[j] * z2) + t3[j] * z3) + t4[j] * z4;
}

/* anchor(rows, z, block, size, k1, dt, u_max, fall) -> (over, lost): point_mass._Anchor.__init__'s block.
 *
 * rows: closed_loop's body rows, C-contiguous (5, 5, chunk) as _Table.rows (component i of z, row r, tick j);
 * block: a writable C-contiguous (7, size) array, filled with, for each tick j < size after the anchor,
 *   rows 0-4: sum_i rows[i, r, j] z[i] as point_mass._apply sums it (((t0 z0 + t1 z1) + t2 z2) + t3 z3) + t4 z4:
 *     x, v after the tick, its eq (2) torque u, the eq (3) reference x_ref, v_ref at its start;
 *   row 5: |x_ref - x| (np.abs(np.subtract(x_ref, x)));  row 6: t = (k1 + j) dt (point_mass._clock: k dt).
 * over: the ticks with |u| > u_max, lost: those with |x_ref - x| > fall, each looked for only where the
 * Python code looks: when the row's largest (np.maximum.reduce: NaN if any is NaN) or smallest says so. */
static PyObject *anchor(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 8) {
        PyErr_SetString(PyExc_TypeError, "anchor(rows, z, block, size, k1, dt, u_max, fall) takes 8 arguments");
        return NULL;
    }
    double z[STATE], dt, u_max, fall;
    if (state_of(args[1], z) < 0) return NULL;
    const Py_ssize_t size = PyLong_AsSsize_t(args[3]);
    if (size == -1 && PyErr_Occurred()) return NULL;
    const long long k1 = PyLong_AsLongLong(args[4]);
    if (k1 == -1 && PyErr_Occurred()) return NULL;
    if (as_double(args[5], &dt) < 0 || as_double(args[6], &u_max) < 0 || as_double(args[7], &fall) < 0) return NULL;
    Py_buffer rv, bv;
    if (get_doubles(args[0], &rv, 0, 0, "rows") < 0) return NULL;
    if (get_doubles(args[2], &bv, 1, 0, "block") < 0) {
        PyBuffer_Release(&rv);
        return NULL;
    }
    const Py_ssize_t cells = rv.len / (Py_ssize_t)sizeof(double), chunk = cells / (STATE * BODY);
    if (cells != chunk * STATE * BODY || size < 1 || size > chunk ||
        bv.len != (Py_ssize_t)sizeof(double) * ROWS * size) {
        PyErr_Format(PyExc_ValueError, "anchor: rows must be (5, 5, chunk), block (7, size), 1 <= size <= chunk "
                                       "(got %zd cells, block of %zd, size %zd)",
                     cells, bv.len / (Py_ssize_t)sizeof(double), size);
        PyBuffer_Release(&rv);
        PyBuffer_Release(&bv);
        return NULL;
    }
    const double *table = (const double *)rv.buf;
    double *block = (double *)bv.buf;
    for (int r = 0; r < BODY; r++) {
        /* the usual sizes with a constant count, so that the compiler may use vector registers (the same
         * operations on two or four ticks at once: the same roundings, bit for bit) */
        if (size == 512)
            apply_row(table, chunk, r, z, 512, block + r * 512);
        else if (size == 128)
            apply_row(table, chunk, r, z, 128, block + r * 128);
        else
            apply_row(table, chunk, r, z, size, block + r * size);
    }
    const double *x = block, *u = block + 2 * size, *x_ref = block + 3 * size;
    double *err = block + 5 * size, *t = block + 6 * size;
    /* np.maximum.reduce / np.minimum.reduce of u and of |x_ref - x|: NaN as soon as one entry is NaN (then
     * the Python code lists no tick: its comparisons with NaN are false) */
    double top_u = u[0], low_u = u[0], top_err = fabs(x_ref[0] - x[0]);
    for (Py_ssize_t j = 0; j < size; j++) {
        const double e = fabs(x_ref[j] - x[j]), uj = u[j];
        err[j] = e;
        t[j] = (double)(k1 + j) * dt;
        top_u = (uj > top_u || uj != uj) ? uj : top_u;
        low_u = (uj < low_u || uj != uj) ? uj : low_u;
        top_err = (e > top_err || e != e) ? e : top_err;
    }
    const int nan_u = isnan(top_u), nan_err = isnan(top_err);
    const int any_over = !nan_u && (top_u > u_max || low_u < -u_max), any_lost = !nan_err && top_err > fall;
    PyObject *over = ticks_where(u, size, u_max, 1, any_over);
    PyObject *lost = over == NULL ? NULL : ticks_where(err, size, fall, 0, any_lost);
    PyBuffer_Release(&rv);
    PyBuffer_Release(&bv);
    if (lost == NULL) {
        Py_XDECREF(over);
        return NULL;
    }
    PyObject *pair = PyTuple_Pack(2, over, lost);
    Py_DECREF(over);
    Py_DECREF(lost);
    return pair;
}

/* window(block, o, end, cols) -> top: point_mass.PointMassPlant._from_anchor's copy of an anchor's ticks
 * o <= j < end (cols = block[:, o:end].copy(), into a writable C-contiguous (7, end - o) array) and
 * _stretch's largest |x_ref - x| over them (float(np.maximum.reduce(cols[5])): NaN if any is NaN). */
static PyObject *window(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "window(block, o, end, cols) takes 4 arguments");
        return NULL;
    }
    const Py_ssize_t o = PyLong_AsSsize_t(args[1]);
    if (o == -1 && PyErr_Occurred()) return NULL;
    const Py_ssize_t end = PyLong_AsSsize_t(args[2]);
    if (end == -1 && PyErr_Occurred()) return NULL;
    Py_buffer bv, cv;
    if (get_doubles(args[0], &bv, 0, 0, "block") < 0) return NULL;
    if (get_doubles(args[3], &cv, 1, 0, "cols") < 0) {
        PyBuffer_Release(&bv);
        return NULL;
    }
    const Py_ssize_t size = bv.len / (Py_ssize_t)(sizeof(double) * ROWS), n = end - o;
    if (bv.len != (Py_ssize_t)sizeof(double) * ROWS * size || o < 0 || n < 1 || end > size ||
        cv.len != (Py_ssize_t)sizeof(double) * ROWS * n) {
        PyErr_Format(PyExc_ValueError, "window: block (7, size), 0 <= o < end <= size, cols (7, end - o) "
                                       "(got o %zd, end %zd, size %zd)", o, end, size);
        PyBuffer_Release(&bv);
        PyBuffer_Release(&cv);
        return NULL;
    }
    const double *block = (const double *)bv.buf;
    double *cols = (double *)cv.buf;
    for (int r = 0; r < ROWS; r++) memcpy(cols + r * n, block + r * size + o, sizeof(double) * (size_t)n);
    const double *err = cols + 5 * n;
    double top = err[0];
    for (Py_ssize_t j = 1; j < n && !isnan(top); j++) {
        if (isnan(err[j]) || err[j] > top) top = err[j];
    }
    PyBuffer_Release(&bv);
    PyBuffer_Release(&cv);
    return PyFloat_FromDouble(top);
}

/* The two floats of a point (a tuple or list), as ConstraintLine's a and b. */
static int point_of(PyObject *owner, PyObject *name, double *p) {
    PyObject *value = PyObject_GetAttr(owner, name);
    if (value == NULL) return -1;
    PyObject *seq = PySequence_Fast(value, "a line's point must be a pair (x, z)");
    Py_DECREF(value);
    if (seq == NULL) return -1;
    int ok = PySequence_Fast_GET_SIZE(seq) == 2;
    if (!ok) PyErr_SetString(PyExc_TypeError, "a line's point must be a pair (x, z)");
    for (int i = 0; ok && i < 2; i++) ok = as_double(PySequence_Fast_GET_ITEM(seq, i), &p[i]) == 0;
    Py_DECREF(seq);
    return ok ? 0 : -1;
}

/* (a0, a1, slope) of a controller.ConstraintLine: slope = (b1 - a1) / (b0 - a0), 0 for a vertical pair of
 * points, as ConstraintLine.slope computes it. */
static int line_of(PyObject *line, double *c) {
    static PyObject *a_name = NULL, *b_name = NULL;
    if (a_name == NULL && (a_name = PyUnicode_InternFromString("a")) == NULL) return -1;
    if (b_name == NULL && (b_name = PyUnicode_InternFromString("b")) == NULL) return -1;
    double a[2], b[2];
    if (point_of(line, a_name, a) < 0 || point_of(line, b_name, b) < 0) return -1;
    const double dx = b[0] - a[0];
    c[0] = a[0];
    c[1] = a[1];
    c[2] = dx == 0.0 ? 0.0 : (b[1] - a[1]) / dx;
    return 0;
}

/* A float attribute of an object (a Motion's t_mid, blend). */
static int float_attr(PyObject *owner, const char *name, double *out) {
    PyObject *value = PyObject_GetAttrString(owner, name);
    if (value == NULL) return -1;
    const int status = as_double(value, out);
    Py_DECREF(value);
    return status;
}

/* hips(motion, t, x_rel, out) -> None: plant.Motion.hips of ``motion`` into ``out`` (n, 2); NotImplemented
 * (nothing done) when t, x_rel or out are arrays of another kind, which the numpy code takes.
 *
 * t, x_rel: 1-D float64 arrays of n entries (any stride; t ascending); out: a writable C-contiguous (n, 2);
 * from the motion: x0 = support[0] [m], the foothold's x; line_in, line_out (None: not planned yet), t_mid, blend.
 * For each sample: x = x_rel + x0, z = (x - a0) slope + a1 on line_in (ConstraintLine.height); with line_out,
 * after t_mid: line_out's height (blend <= 0), or z + w (z_out - z) with the minimum-jerk weight
 * w = s^3 (10 + s (-15 + 6 s)) of s = (t - t_mid) / blend clamped into [0, 1] (controller.hip_height), each
 * step as Motion.hips computes it, including its short cuts (all before the blend: z as is; all after it: w
 * is not computed, the whole change is added). */
static PyObject *hips(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "hips(motion, t, x_rel, out) takes 4 arguments");
        return NULL;
    }
    PyObject *motion = args[0];
    double x0, t_mid, blend, in[3], lo[3];
    if (float_attr(motion, "t_mid", &t_mid) < 0 || float_attr(motion, "blend", &blend) < 0) return NULL;
    PyObject *support = PyObject_GetAttrString(motion, "support");
    if (support == NULL) return NULL;
    PyObject *first = PySequence_GetItem(support, 0);
    Py_DECREF(support);
    if (first == NULL) return NULL;
    const int bad_x0 = as_double(first, &x0);
    Py_DECREF(first);
    if (bad_x0 < 0) return NULL;
    PyObject *line_in = PyObject_GetAttrString(motion, "line_in");
    if (line_in == NULL) return NULL;
    const int bad_in = line_of(line_in, in);
    Py_DECREF(line_in);
    if (bad_in < 0) return NULL;
    PyObject *line_out = PyObject_GetAttrString(motion, "line_out");
    if (line_out == NULL) return NULL;
    const int planned = line_out != Py_None;
    const int bad_out = planned ? line_of(line_out, lo) : 0;
    Py_DECREF(line_out);
    if (bad_out < 0) return NULL;
    Py_buffer tv, xv, ov;
    /* arrays of another kind (lists, other dtypes, a strided out): NotImplemented, for the numpy code */
    if (get_doubles(args[1], &tv, 0, 1, "t") < 0) goto other_kind;
    if (get_doubles(args[2], &xv, 0, 1, "x_rel") < 0) {
        PyBuffer_Release(&tv);
        goto other_kind;
    }
    if (get_doubles(args[3], &ov, 1, 0, "out") < 0) {
        PyBuffer_Release(&tv);
        PyBuffer_Release(&xv);
        goto other_kind;
    }
    const Py_ssize_t n = xv.shape[0];
    if (tv.shape[0] != n || ov.len != (Py_ssize_t)sizeof(double) * 2 * n) {
        PyErr_Format(PyExc_ValueError, "hips: t (%zd), x_rel (%zd) and out (n, 2) must have as many samples",
                     tv.shape[0], n);
        PyBuffer_Release(&tv);
        PyBuffer_Release(&xv);
        PyBuffer_Release(&ov);
        return NULL;
    }
    double *out = (double *)ov.buf;
    for (Py_ssize_t i = 0; i < n; i++) {
        const double x = at(&xv, i) + x0;
        out[2 * i] = x;
        out[2 * i + 1] = (x - in[0]) * in[2] + in[1];
    }
    if (planned && n > 0) {
        if (blend <= 0.0) {
            for (Py_ssize_t i = 0; i < n; i++)
                if (at(&tv, i) >= t_mid) out[2 * i + 1] = lo[1] + lo[2] * (out[2 * i] - lo[0]);
        } else if (!((at(&tv, n - 1) - t_mid) / blend <= 0.0)) {
            const int weighed = (at(&tv, 0) - t_mid) / blend < 1.0;
            const int low = weighed && (at(&tv, 0) - t_mid) / blend < 0.0;
            const int high = weighed && (at(&tv, n - 1) - t_mid) / blend > 1.0;
            for (Py_ssize_t i = 0; i < n; i++) {
                double change = (out[2 * i] - lo[0]) * lo[2] + lo[1] - out[2 * i + 1];
                if (weighed) {
                    double s = (at(&tv, i) - t_mid) / blend;
                    if (low && s <= 0.0) s = 0.0; /* np.maximum(s, 0.0): +0.0 for -0.0 too, NaN stays NaN */
                    if (high && s > 1.0) s = 1.0; /* np.minimum(s, 1.0) */
                    double w = s * s * s;
                    double poly = s * 6.0 + -15.0;
                    poly = poly * s + 10.0;
                    w = w * poly;
                    change = change * w;
                }
                out[2 * i + 1] = out[2 * i + 1] + change;
            }
        }
    }
    PyBuffer_Release(&tv);
    PyBuffer_Release(&xv);
    PyBuffer_Release(&ov);
    Py_RETURN_NONE;
other_kind:
    if (!PyErr_ExceptionMatches(PyExc_TypeError)) return NULL;
    PyErr_Clear();
    Py_RETURN_NOTIMPLEMENTED;
}

/* first_tick(threshold, dt, after) -> k or None: plant.first_tick, the first servo tick k > after whose time
 * k dt [s] is >= threshold [s], compared as the servo loop compares (k dt a double product). None where the
 * Python code is left to decide (it raises or loops there, or its integers pass 2^52): a threshold or
 * threshold / dt that is not finite, dt <= 0, or ticks beyond 2^52. */
static PyObject *first_tick(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "first_tick(threshold, dt, after) takes 3 arguments");
        return NULL;
    }
    double threshold, dt;
    if (as_double(args[0], &threshold) < 0 || as_double(args[1], &dt) < 0) return NULL;
    int overflow = 0;
    const long long after = PyLong_AsLongLongAndOverflow(args[2], &overflow);
    if (after == -1 && PyErr_Occurred()) return NULL;
    const double limit = 4503599627370496.0; /* 2^52 */
    const double q = isfinite(threshold) && dt > 0.0 ? threshold / dt : NAN;
    if (overflow || !isfinite(q) || fabs(q) >= limit || (double)after >= limit || (double)after <= -limit)
        Py_RETURN_NONE;
    const long long up = (long long)ceil(q); /* math.ceil(threshold / dt) */
    long long k = after + 1 > up ? after + 1 : up;
    while (k - 1 > after && (double)(k - 1) * dt >= threshold) k--;
    while ((double)k * dt < threshold) k++;
    return PyLong_FromLongLong(k);
}

/* -- the paper's foothold selection (planner.select_footholds over intervals.py's plain interval functions) */

typedef struct {
    double *a, *b; /* the intervals [a[i], b[i]], sorted and disjoint */
    Py_ssize_t n;
} Spans;

/* intervals.clip: xs cut to [lo, hi] (max(a, lo), min(b, hi) as the builtins pick: the first of equal ones). */
static void clip_spans(const Spans *xs, double lo, double hi, Spans *out) {
    out->n = 0;
    for (Py_ssize_t i = 0; i < xs->n; i++) {
        const double a = lo > xs->a[i] ? lo : xs->a[i], b = hi < xs->b[i] ? hi : xs->b[i];
        if (a <= b) {
            out->a[out->n] = a;
            out->b[out->n++] = b;
        }
    }
}

/* intervals.merge_sorted of [(a + lo, b + hi) for a, b in xs]: the Minkowski sum of a reachable area. */
static void reach_spans(const Spans *xs, double lo, double hi, Spans *out) {
    out->n = 0;
    for (Py_ssize_t i = 0; i < xs->n; i++) {
        const double a = xs->a[i] + lo, b = xs->b[i] + hi;
        if (out->n > 0 && a <= out->b[out->n - 1]) {
            if (b > out->b[out->n - 1]) out->b[out->n - 1] = b;
        } else {
            out->a[out->n] = a;
            out->b[out->n++] = b;
        }
    }
}

/* intervals.intersect: the product of two sets of sorted disjoint intervals (touching ends give a point). */
static void intersect_spans(const Spans *xs, const Spans *ys, Spans *out) {
    Py_ssize_t i = 0, j = 0;
    out->n = 0;
    while (i < xs->n && j < ys->n) {
        const double xa = xs->a[i], xb = xs->b[i], ya = ys->a[j], yb = ys->b[j];
        const double a = ya > xa ? ya : xa, b = yb < xb ? yb : xb;
        if (a <= b) {
            out->a[out->n] = a;
            out->b[out->n++] = b;
        }
        if (xb < yb)
            i++;
        else
            j++;
    }
}

/* intervals.closest_point: the point of xs closest to target (the lower on a tie); 0 if xs is empty. The
 * interval search is bisect_right(xs, (target, inf)) - 1, whose tuple comparison is target < a. */
static int closest_in(const Spans *xs, double target, double *point) {
    if (xs->n == 0) return 0;
    Py_ssize_t lo = 0, hi = xs->n;
    while (lo < hi) {
        const Py_ssize_t mid = (lo + hi) / 2;
        if (target < xs->a[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    const Py_ssize_t i = lo - 1;
    if (i >= 0 && target <= xs->b[i]) {
        *point = target;
        return 1;
    }
    if (i < 0) {
        *point = xs->a[i + 1]; /* nothing below: the first start (xs is not empty) */
        return 1;
    }
    const double below = xs->b[i];
    if (i + 1 >= xs->n || target - below <= xs->a[i + 1] - target)
        *point = below;
    else
        *point = xs->a[i + 1];
    return 1;
}

/* The spans as a tuple of (a, b) float tuples (IntervalSet's plain intervals). */
static PyObject *spans_tuple(const Spans *xs) {
    PyObject *out = PyTuple_New(xs->n);
    if (out == NULL) return NULL;
    for (Py_ssize_t i = 0; i < xs->n; i++) {
        PyObject *pair = Py_BuildValue("(dd)", xs->a[i], xs->b[i]);
        if (pair == NULL) {
            Py_DECREF(out);
            return NULL;
        }
        PyTuple_SET_ITEM(out, i, pair);
    }
    return out;
}

static PyObject *float_or_none(int have, double value) {
    if (!have) Py_RETURN_NONE;
    return PyFloat_FromDouble(value);
}

/* select(xs, p, s_min, s_max, s_d, s_step, eps, eps_first) -> (p1, p2, s1, s2, stepping): steps (1)-(5) of
 * §6.3, and (2)'-(5)' when there is no foothold two steps ahead, as planner.select_footholds computes them
 * on M's intervals xs (a tuple of (a, b) float tuples, sorted and disjoint) from the foothold p [m]:
 *   (1) S1 = M & [p + s_min - eps_first, p + s_max + eps_first];
 *   (2) S2 = M & (S1 + [s_min - eps, s_max + eps]); (3) P2 = closest(S2, p + 2 s_d);
 *   (4) S1 & [P2 - hi - eps, P2 - lo + eps]; (5) P1 = its point closest to p + s_d; or, S2 empty:
 *   (2)' S3 = M & (S1 + [-hi, -lo]); (3)' P2 = closest(S3, p + s_step); (4)' S1 & [P2 + lo - eps, P2 + hi + eps];
 *   (5)' P1 = its point closest to p + s_d (lo, hi = s_min - eps, s_max + eps). p1, p2: floats or None; s2 is
 *   S3 in a stepping gait. */
static PyObject *select_footholds(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 8) {
        PyErr_SetString(PyExc_TypeError, "select(xs, p, s_min, s_max, s_d, s_step, eps, eps_first) takes 8 arguments");
        return NULL;
    }
    double v[7];
    for (int i = 0; i < 7; i++)
        if (as_double(args[1 + i], &v[i]) < 0) return NULL;
    const double p = v[0], s_min = v[1], s_max = v[2], s_d = v[3], s_step = v[4], eps = v[5], eps_first = v[6];
    PyObject *seq = PySequence_Fast(args[0], "xs must be a tuple of (a, b) intervals");
    if (seq == NULL) return NULL;
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    /* M, S1, the reachable area, S2 (or S3), the cut S1: at most 2 n + 1 intervals each */
    double *memory = PyMem_Malloc(sizeof(double) * 2 * (5 * (2 * n + 1)));
    if (memory == NULL) {
        Py_DECREF(seq);
        return PyErr_NoMemory();
    }
    Spans sets[5];
    for (int k = 0; k < 5; k++) {
        sets[k].a = memory + 2 * k * (2 * n + 1);
        sets[k].b = sets[k].a + (2 * n + 1);
        sets[k].n = 0;
    }
    Spans *m = &sets[0], *s1 = &sets[1], *area = &sets[2], *s2 = &sets[3], *cut = &sets[4];
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *pair = items[i];
        if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2) {
            PyErr_SetString(PyExc_TypeError, "xs must be a tuple of (a, b) intervals");
            goto fail;
        }
        if (as_double(PyTuple_GET_ITEM(pair, 0), &m->a[i]) < 0 || as_double(PyTuple_GET_ITEM(pair, 1), &m->b[i]) < 0)
            goto fail;
    }
    m->n = n;
    Py_DECREF(seq);
    seq = NULL;
    const double lo = s_min - eps, hi = s_max + eps;
    double p1 = 0.0, p2 = 0.0;
    int have1 = 0, have2 = 0, stepping = 0;
    clip_spans(m, p + s_min - eps_first, p + s_max + eps_first, s1); /* (1) */
    reach_spans(s1, lo, hi, area);
    intersect_spans(m, area, s2); /* (2) */
    if (s2->n > 0) {
        have2 = closest_in(s2, p + 2 * s_d, &p2);                  /* (3) */
        clip_spans(s1, p2 - hi - eps, p2 - lo + eps, cut);          /* (4) */
        have1 = closest_in(cut, p + s_d, &p1);                      /* (5) */
    } else {
        stepping = 1;
        reach_spans(s1, -hi, -lo, area);
        intersect_spans(m, area, s2);                               /* (2)' */
        have2 = closest_in(s2, p + s_step, &p2);                    /* (3)' */
        if (have2) {
            clip_spans(s1, p2 + lo - eps, p2 + hi + eps, cut);      /* (4)' */
            have1 = closest_in(cut, p + s_d, &p1);                  /* (5)' */
        }
    }
    PyObject *first = float_or_none(have1, p1), *second = float_or_none(have2, p2);
    PyObject *t1 = spans_tuple(s1), *t2 = spans_tuple(s2);
    PyMem_Free(memory);
    PyObject *result = NULL;
    if (first != NULL && second != NULL && t1 != NULL && t2 != NULL)
        result = PyTuple_Pack(5, first, second, t1, t2, stepping ? Py_True : Py_False);
    Py_XDECREF(first);
    Py_XDECREF(second);
    Py_XDECREF(t1);
    Py_XDECREF(t2);
    return result;
fail:
    Py_XDECREF(seq);
    PyMem_Free(memory);
    return NULL;
}

static PyMethodDef methods[] = {
    {"anchor", (PyCFunction)(void (*)(void))anchor, METH_FASTCALL,
     "anchor(rows, z, block, size, k1, dt, u_max, fall) -> (over, lost): point_mass._Anchor's block"},
    {"window", (PyCFunction)(void (*)(void))window, METH_FASTCALL,
     "window(block, o, end, cols) -> top: an anchor's ticks o..end-1 into cols and their largest |x_ref - x|"},
    {"hips", (PyCFunction)(void (*)(void))hips, METH_FASTCALL,
     "hips(motion, t, x_rel, out) -> None or NotImplemented: plant.Motion.hips into out"},
    {"first_tick", (PyCFunction)(void (*)(void))first_tick, METH_FASTCALL,
     "first_tick(threshold, dt, after) -> k or None: plant.first_tick (None: left to the Python code)"},
    {"select", (PyCFunction)(void (*)(void))select_footholds, METH_FASTCALL,
     "select(xs, p, s_min, s_max, s_d, s_step, eps, eps_first) -> (p1, p2, s1, s2, stepping): §6.3's selection"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_c_loop",
                                    "The event loop's hot arithmetic (plant anchors, hips at the samples, foothold selection).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__c_loop(void) { return PyModule_Create(&module); }
