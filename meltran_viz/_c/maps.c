/* The map path's loops (meltran_viz/map_batch.py, map_log.py): the readings of a run one after another.

Each function does, on Python lists of floats, the IEEE operations the Python code it mirrors does, in the
same order (setup.py forbids fused multiply-adds and reassociation), and appends to or returns the same Python
objects where that code keeps a list's own element (a reading's x as the frontier's end): the map and its log
are the same bit for bit on either path (tests/test_map_kernels.py runs both). A kernel reads only what it is
handed; anything that is not a list of exact floats where one is expected is a TypeError, or (inside a run)
the point where it hands the reading back to the Python code, which then takes it as it always did. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

/* A float argument as a C double (-1 and an exception set if it is not a number). */
static int as_double(PyObject *o, double *out) {
    if (PyFloat_CheckExact(o)) {
        *out = PyFloat_AS_DOUBLE(o);
        return 0;
    }
    *out = PyFloat_AsDouble(o);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

static int need_list(PyObject *o, const char *what) {
    if (!PyList_Check(o)) {
        PyErr_Format(PyExc_TypeError, "%s must be a list, got %.100s", what, Py_TYPE(o)->tp_name);
        return -1;
    }
    return 0;
}

/* Append a new float v to the list (0, or -1 with an exception). */
static int append_double(PyObject *list, double v) {
    PyObject *f = PyFloat_FromDouble(v);
    if (f == NULL) return -1;
    int rc = PyList_Append(list, f);
    Py_DECREF(f);
    return rc;
}

/* Python's a // b for b > 0 (floor division: C's / truncates towards 0). */
static Py_ssize_t floor_div(Py_ssize_t a, Py_ssize_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/* map_batch._surely_quiet_after(noise, diffs[m:] + [diff], floor), for the gauge whose fields are given:
   ``new`` differences since its re-estimate, ``over`` kept ones over its ``cut``, ``size`` kept in all,
   ``floor_ok`` its floor == floor. True (1) if fewer of all its differences lie over the cut than it takes to
   put the re-estimate's median over it: the noise surely leaves eq (11)'s level where it was. 0: not surely
   (also where a difference is not a float: the Python code tells). */
static int surely_quiet_after(PyObject *diffs, Py_ssize_t m, double diff, Py_ssize_t new, Py_ssize_t over,
                              Py_ssize_t size, double cut, int floor_ok, Py_ssize_t every, Py_ssize_t samples) {
    Py_ssize_t count = PyList_GET_SIZE(diffs);
    if (m < 0) m = m + count < 0 ? 0 : m + count; /* diffs[m:], as Python slices */
    if (m > count) m = count;
    Py_ssize_t fresh = count - m + 1, total = new + fresh;
    if (!floor_ok || total < every) return 0;
    for (Py_ssize_t k = m; k < count; k++) {
        PyObject *o = PyList_GET_ITEM(diffs, k);
        if (!PyFloat_CheckExact(o)) return 0; /* (not a float: the Python code tells) */
        if (cut < fabs(PyFloat_AS_DOUBLE(o))) over++;
    }
    if (cut < fabs(diff)) over++;
    Py_ssize_t mod = total % every; /* total >= every > 0 here */
    Py_ssize_t n = size + fresh - mod;
    if (n > samples) n = samples;
    return over <= n - 1 - floor_div(n, 2);
}

/* plain_run(xs, zs, j, stop, px, s, e, limit, r, sure, top_dy, top_jump, z1, z2, z3, ends, dys, diffs,
             at, m, new, over, size, cut, floor_ok, every, samples) -> (j, e, px, z1, z2, z3, at)

   The body of map_batch.run_end's loop over readings j, j+1, ... (before ``stop``) for as long as each is
   plain: an exact float echo x within [-sure, sure] of the last one px and not behind the frontier
   interval's start s, eq (11)'s dy = (z + z1 - z2 - z3) / 4 within [-top_dy, top_dy] and the jump
   diff = z - z1 within [-top_jump, top_jump] (``quiet_bounds``), where x passes the frontier's end e, x - r
   short of ``limit`` (``frontier_limit``; e becomes x), and at the reading ``at`` whose difference makes the
   noise gauge re-estimate, the gauge surely quiet after it (``_surely_quiet_after`` on the gauge's fields
   new, over, size, cut, floor_ok, the run's differences from m on and this one; then ``at`` moves on by
   ``every``). For each it appends e, dy and diff to ends, dys and diffs and shifts (z3, z2, z1, px) on, as
   the Python body does. It returns at the first reading that is not plain (or at stop, or the end of xs):
   the index of that reading and the state (e, px, z1, z2, z3, at) the Python body goes on from (its own
   tests take that reading: a hole, a repeated proposal, a band, the gauge's re-estimate, ...). The caller
   calls it only where no proposal is watched (the judge looks at every reading near one). */
static PyObject *plain_run(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 27) {
        PyErr_SetString(PyExc_TypeError, "plain_run takes 27 arguments");
        return NULL;
    }
    PyObject *xs = args[0], *zs = args[1], *ends = args[15], *dys = args[16], *diffs = args[17];
    if (need_list(xs, "xs") || need_list(zs, "zs") || need_list(ends, "ends") || need_list(dys, "dys") ||
        need_list(diffs, "diffs"))
        return NULL;
    Py_ssize_t j = PyLong_AsSsize_t(args[2]), stop = PyLong_AsSsize_t(args[3]), at = PyLong_AsSsize_t(args[18]),
               m = PyLong_AsSsize_t(args[19]), g_new = PyLong_AsSsize_t(args[20]),
               g_over = PyLong_AsSsize_t(args[21]), g_size = PyLong_AsSsize_t(args[22]),
               every = PyLong_AsSsize_t(args[25]), samples = PyLong_AsSsize_t(args[26]);
    if (PyErr_Occurred()) return NULL;
    double px, s, e, limit, r, sure, top_dy, top_jump, z1, z2, z3, cut;
    if (as_double(args[4], &px) || as_double(args[5], &s) || as_double(args[6], &e) ||
        as_double(args[7], &limit) || as_double(args[8], &r) || as_double(args[9], &sure) ||
        as_double(args[10], &top_dy) || as_double(args[11], &top_jump) || as_double(args[12], &z1) ||
        as_double(args[13], &z2) || as_double(args[14], &z3) || as_double(args[23], &cut))
        return NULL;
    int floor_ok = PyObject_IsTrue(args[24]);
    if (floor_ok < 0) return NULL;
    if (j < 0 || every <= 0) {
        PyErr_SetString(PyExc_ValueError, "plain_run: needs j >= 0 and every > 0");
        return NULL;
    }
    if (stop > PyList_GET_SIZE(xs)) stop = PyList_GET_SIZE(xs);
    /* the objects the Python state holds (a reading's own x and z once it is taken) */
    PyObject *e_obj = args[6], *px_obj = args[4], *z1_obj = args[12], *z2_obj = args[13], *z3_obj = args[14];
    const double low_gap = -sure, low_dy = -top_dy, low_jump = -top_jump;
    for (; j < stop; j++) {
        if (j >= PyList_GET_SIZE(zs) || j >= PyList_GET_SIZE(xs)) break; /* (the Python body raises there) */
        PyObject *xo = PyList_GET_ITEM(xs, j), *zo = PyList_GET_ITEM(zs, j);
        if (!PyFloat_CheckExact(xo) || !PyFloat_CheckExact(zo)) break;
        double x = PyFloat_AS_DOUBLE(xo), z = PyFloat_AS_DOUBLE(zo);
        double gap = x - px;
        if (!(low_gap <= gap && gap <= sure && x >= s)) break; /* a hole, no echo (NaN), behind the frontier */
        double diff = z - z1;
        double dy = (z + z1 - z2 - z3) / 4.0; /* eq (11), as step_indicator_of: ((z + z1) - z2) - z3 */
        if (!(low_dy <= dy && dy <= top_dy && low_jump <= diff && diff <= top_jump)) break;
        int past = x > e;
        if (past && x - r >= limit) break; /* M's end would reach a band */
        if (j == at) { /* the gauge re-estimates here: on only if that surely leaves the noise quiet */
            if (!surely_quiet_after(diffs, m, diff, g_new, g_over, g_size, cut, floor_ok, every, samples)) break;
            at += every;
        }
        if (past) {
            e = x;
            e_obj = xo;
        }
        if (PyList_Append(ends, e_obj) || append_double(dys, dy) || append_double(diffs, diff)) return NULL;
        z3 = z2, z2 = z1, z1 = z, px = x;
        z3_obj = z2_obj, z2_obj = z1_obj, z1_obj = zo, px_obj = xo;
    }
    return Py_BuildValue("(nOOOOOn)", j, e_obj, px_obj, z1_obj, z2_obj, z3_obj, at);
}

/* snapshots_due(scan_end, gap, prev, logged, resolution) -> (picked, prev, logged, last)

   map_log.MapLog.run's loop over a run's readings: M's end after reading i is c = scan_end[i] - gap; where
   it moved (c != prev) and lies more than ``resolution`` (SNAPSHOT_RESOLUTION) from the end logged last,
   a snapshot is due after reading i (``picked``, in order) and c is logged. Returns the picked indices,
   M's end and the end logged after the run, and the index of the last picked reading (-1: none). */
static PyObject *snapshots_due(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "snapshots_due takes 5 arguments");
        return NULL;
    }
    PyObject *ends = args[0];
    if (need_list(ends, "scan_end")) return NULL;
    double gap, prev, logged, resolution;
    if (as_double(args[1], &gap) || as_double(args[2], &prev) || as_double(args[3], &logged) ||
        as_double(args[4], &resolution))
        return NULL;
    PyObject *picked = PyList_New(0);
    if (picked == NULL) return NULL;
    Py_ssize_t last = -1;
    for (Py_ssize_t i = 0; i < PyList_GET_SIZE(ends); i++) {
        double e;
        if (as_double(PyList_GET_ITEM(ends, i), &e)) goto fail;
        double c = e - gap; /* M's end after reading i */
        if (c != prev) {    /* it moved: compared with the last snapshot, as MapLog._snapshot does */
            prev = c;
            if (fabs(c - logged) > resolution) {
                PyObject *io = PyLong_FromSsize_t(i);
                if (io == NULL) goto fail;
                int rc = PyList_Append(picked, io);
                Py_DECREF(io);
                if (rc) goto fail;
                logged = c, last = i;
            }
        }
    }
    return Py_BuildValue("(Nddn)", picked, prev, logged, last);
fail:
    Py_DECREF(picked);
    return NULL;
}

/* merge_points(xs, zs, xl, zl, bound) -> bool

   map_points.SortedPoints.insert_many on its live tail (xs, zs), sorted by x: the points (xl, zl) go in as a
   stable sort of the tail's points past min(xl) followed by the new ones in order would place them (each
   after the points of equal x already there, the new ones in their order: ``insert`` one by one); where
   they all go past the end in order, appended. False, with nothing changed, where the Python code must do
   it: a point behind ``bound`` (the frozen chunks thaw first), an x or a tail x that is not an exact float
   or is NaN (the sort's order is then not the one of numbers), a tail out of order, lists of unequal
   lengths. */
static PyObject *merge_points(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "merge_points takes 5 arguments");
        return NULL;
    }
    PyObject *xs = args[0], *zs = args[1], *xl = args[2], *zl = args[3];
    if (need_list(xs, "xs") || need_list(zs, "zs") || need_list(xl, "xl") || need_list(zl, "zl")) return NULL;
    double bound;
    if (as_double(args[4], &bound)) return NULL;
    Py_ssize_t n = PyList_GET_SIZE(xl), size = PyList_GET_SIZE(xs);
    if (n == 0 || n != PyList_GET_SIZE(zl) || size != PyList_GET_SIZE(zs)) Py_RETURN_FALSE;
    double lo = 0.0;
    int ordered = 1; /* xl nondecreasing: sorted(xl) == xl for numbers */
    for (Py_ssize_t k = 0; k < n; k++) {
        PyObject *o = PyList_GET_ITEM(xl, k);
        if (!PyFloat_CheckExact(o)) Py_RETURN_FALSE;
        double v = PyFloat_AS_DOUBLE(o);
        if (v != v) Py_RETURN_FALSE;
        if (k == 0 || v < lo) lo = v; /* min(xl) */
        if (k > 0 && v < PyFloat_AS_DOUBLE(PyList_GET_ITEM(xl, k - 1))) ordered = 0;
    }
    if (lo < bound) Py_RETURN_FALSE;
    if (size > 0) {
        PyObject *last = PyList_GET_ITEM(xs, size - 1);
        if (!PyFloat_CheckExact(last) || PyFloat_AS_DOUBLE(last) != PyFloat_AS_DOUBLE(last)) Py_RETURN_FALSE;
    }
    double x0 = PyFloat_AS_DOUBLE(PyList_GET_ITEM(xl, 0));
    if (ordered && (size == 0 || x0 >= PyFloat_AS_DOUBLE(PyList_GET_ITEM(xs, size - 1)))) {
        /* forward past the end, in order: appended (insert_many's first case) */
        for (Py_ssize_t k = 0; k < n; k++) {
            if (PyList_Append(xs, PyList_GET_ITEM(xl, k)) || PyList_Append(zs, PyList_GET_ITEM(zl, k))) return NULL;
        }
        Py_RETURN_TRUE;
    }
    /* p = bisect_right(xs, lo): the first tail point past lo (the tail's x checked as numbers on the way) */
    Py_ssize_t a = 0, b = size;
    while (a < b) {
        Py_ssize_t mid = a + (b - a) / 2;
        PyObject *o = PyList_GET_ITEM(xs, mid);
        if (!PyFloat_CheckExact(o)) Py_RETURN_FALSE;
        if (lo < PyFloat_AS_DOUBLE(o)) b = mid;
        else a = mid + 1;
    }
    Py_ssize_t p = a, old = size - p, total = old + n;
    for (Py_ssize_t k = p; k < size; k++) { /* numbers, in order (the sort would reorder a tail that is not) */
        PyObject *o = PyList_GET_ITEM(xs, k);
        if (!PyFloat_CheckExact(o) || PyFloat_AS_DOUBLE(o) != PyFloat_AS_DOUBLE(o)) Py_RETURN_FALSE;
        if (k > p && PyFloat_AS_DOUBLE(o) < PyFloat_AS_DOUBLE(PyList_GET_ITEM(xs, k - 1))) Py_RETURN_FALSE;
    }
    /* order: the new points' indices sorted stably by x (insertion sort: a run has some twenty), then
       merged with the tail's (already sorted), the tail's first on equal x */
    Py_ssize_t *order = PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)n);
    PyObject *mx = PyList_New(total), *mz = PyList_New(total);
    if (order == NULL || mx == NULL || mz == NULL) {
        PyMem_Free(order);
        Py_XDECREF(mx);
        Py_XDECREF(mz);
        return PyErr_NoMemory();
    }
    for (Py_ssize_t k = 0; k < n; k++) {
        double v = PyFloat_AS_DOUBLE(PyList_GET_ITEM(xl, k));
        Py_ssize_t t = k;
        while (t > 0 && v < PyFloat_AS_DOUBLE(PyList_GET_ITEM(xl, order[t - 1]))) {
            order[t] = order[t - 1];
            t--;
        }
        order[t] = k;
    }
    Py_ssize_t i = 0, k = 0;
    for (Py_ssize_t out = 0; out < total; out++) {
        PyObject *px, *pz;
        if (k >= n || (i < old && !(PyFloat_AS_DOUBLE(PyList_GET_ITEM(xl, order[k])) <
                                    PyFloat_AS_DOUBLE(PyList_GET_ITEM(xs, p + i))))) {
            px = PyList_GET_ITEM(xs, p + i), pz = PyList_GET_ITEM(zs, p + i);
            i++;
        } else {
            px = PyList_GET_ITEM(xl, order[k]), pz = PyList_GET_ITEM(zl, order[k]);
            k++;
        }
        Py_INCREF(px);
        Py_INCREF(pz);
        PyList_SET_ITEM(mx, out, px);
        PyList_SET_ITEM(mz, out, pz);
    }
    PyMem_Free(order);
    int rc = PyList_SetSlice(xs, p, size, mx);
    if (rc == 0) rc = PyList_SetSlice(zs, p, size, mz);
    Py_DECREF(mx);
    Py_DECREF(mz);
    if (rc) return NULL;
    Py_RETURN_TRUE;
}

/* noise_take(kept, diffs, cut, new, over, over_new, every, samples, in_place)
   -> (kept_after, new, reset, over, over_new) or None

   noise_gauge.NoiseGauge._take after add_many / peek: the gauge's kept |differences| ``kept`` [m] take the
   |diffs| (abs of each, in order); ``over`` counts the kept ones over ``cut`` (cut < v, as float.__lt__),
   ``over_new`` those among the ``new`` ones since the last re-estimate; a re-estimate falls every ``every``
   differences (reset: its sigma is to be taken again), and the oldest beyond the last re-estimate's
   window of ``samples`` are dropped (with their count over the cut). In place (add_many) ``kept`` itself
   changes and is returned; else (peek) a new list is made and ``kept`` is left as it was. None, with nothing
   changed, where a difference or a dropped kept value is not an exact float: the Python code takes them. */
static PyObject *noise_take(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 9) {
        PyErr_SetString(PyExc_TypeError, "noise_take takes 9 arguments");
        return NULL;
    }
    PyObject *kept = args[0], *diffs = args[1];
    if (need_list(kept, "kept") || need_list(diffs, "diffs")) return NULL;
    double cut;
    if (as_double(args[2], &cut)) return NULL;
    Py_ssize_t new0 = PyLong_AsSsize_t(args[3]), over0 = PyLong_AsSsize_t(args[4]),
               over_new0 = PyLong_AsSsize_t(args[5]), every = PyLong_AsSsize_t(args[6]),
               samples = PyLong_AsSsize_t(args[7]);
    if (PyErr_Occurred()) return NULL;
    int in_place = PyObject_IsTrue(args[8]);
    if (in_place < 0) return NULL;
    if (every <= 0 || samples < 0 || new0 < 0) {
        PyErr_SetString(PyExc_ValueError, "noise_take: needs every > 0, samples >= 0, new >= 0");
        return NULL;
    }
    Py_ssize_t n = PyList_GET_SIZE(diffs), size = PyList_GET_SIZE(kept);
    for (Py_ssize_t k = 0; k < n; k++)
        if (!PyFloat_CheckExact(PyList_GET_ITEM(diffs, k))) Py_RETURN_NONE;
    /* the fresh |differences| */
    PyObject *fresh = PyList_New(n);
    if (fresh == NULL) return NULL;
    Py_ssize_t over = 0;
    for (Py_ssize_t k = 0; k < n; k++) {
        double v = fabs(PyFloat_AS_DOUBLE(PyList_GET_ITEM(diffs, k)));
        PyObject *f = PyFloat_FromDouble(v);
        if (f == NULL) {
            Py_DECREF(fresh);
            return NULL;
        }
        PyList_SET_ITEM(fresh, k, f);
        if (cut < v) over++;
    }
    Py_ssize_t total = new0 + n, new, over_new;
    int reset = total >= every;
    if (reset) { /* one re-estimate or more: over_new counts the newest ``new`` ones */
        new = total % every;
        over_new = 0;
        Py_ssize_t start = n - new; /* fresh[len(fresh) - new:], as Python slices (new < n when new0 < every) */
        if (start < 0) start = start + n < 0 ? 0 : start + n;
        if (over)
            for (Py_ssize_t k = start; k < n; k++)
                if (cut < PyFloat_AS_DOUBLE(PyList_GET_ITEM(fresh, k))) over_new++;
    } else {
        new = total;
        over_new = over_new0 + over;
    }
    Py_ssize_t drop = size + n - samples - new; /* the oldest, past the last re-estimate's window */
    for (Py_ssize_t k = 0; k < drop && k < size; k++) /* (the dropped ones are read as numbers) */
        if (!PyFloat_CheckExact(PyList_GET_ITEM(kept, k))) {
            Py_DECREF(fresh);
            Py_RETURN_NONE;
        }
    for (Py_ssize_t k = 0; k < drop && k < size + n; k++) {
        PyObject *o = k < size ? PyList_GET_ITEM(kept, k) : PyList_GET_ITEM(fresh, k - size);
        if (cut < PyFloat_AS_DOUBLE(o)) over--;
    }
    PyObject *after;
    if (in_place) {
        if (PyList_SetSlice(kept, size, size, fresh) || (drop > 0 && PyList_SetSlice(kept, 0, drop, NULL))) {
            Py_DECREF(fresh);
            return NULL;
        }
        after = kept;
        Py_INCREF(after);
    } else { /* (kept + fresh)[drop:] */
        Py_ssize_t from = drop > 0 ? drop : 0, length = size + n - from;
        if (length < 0) length = 0;
        after = PyList_New(length);
        if (after == NULL) {
            Py_DECREF(fresh);
            return NULL;
        }
        for (Py_ssize_t k = 0; k < length; k++) {
            Py_ssize_t src = from + k;
            PyObject *o = src < size ? PyList_GET_ITEM(kept, src) : PyList_GET_ITEM(fresh, src - size);
            Py_INCREF(o);
            PyList_SET_ITEM(after, k, o);
        }
    }
    Py_DECREF(fresh);
    return Py_BuildValue("(NnOnn)", after, new, reset ? Py_True : Py_False, over0 + over, over_new);
}

/* jump_bracket(x, y) -> (lo, hi) or None

   map_equations.jump_bracket: among the last four samples (x, y) [m] (eq 11's window), the two either side of
   the largest height jump |y[k] - y[k-1]| (the first of equal ones, as max() keeps it; NaN never larger),
   as (min, max) of their x (the objects themselves, as min() and max() of two return them): where eq (12) is
   applied to a step eq (11) found. None where the Python code must say it (fewer than four samples, or one
   that is not an exact float). */
static PyObject *jump_bracket(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "jump_bracket takes 2 arguments");
        return NULL;
    }
    if (!(PyList_Check(args[0]) || PyTuple_Check(args[0])) || !(PyList_Check(args[1]) || PyTuple_Check(args[1]))) {
        PyErr_SetString(PyExc_TypeError, "jump_bracket takes lists or tuples");
        return NULL;
    }
    Py_ssize_t nx = PySequence_Fast_GET_SIZE(args[0]), ny = PySequence_Fast_GET_SIZE(args[1]);
    if (nx < 4 || ny < 4) Py_RETURN_NONE;
    PyObject **xo = PySequence_Fast_ITEMS(args[0]) + nx - 4, **yo = PySequence_Fast_ITEMS(args[1]) + ny - 4;
    double y[4];
    for (int k = 0; k < 4; k++) {
        if (!PyFloat_CheckExact(xo[k]) || !PyFloat_CheckExact(yo[k])) Py_RETURN_NONE;
        y[k] = PyFloat_AS_DOUBLE(yo[k]);
    }
    int best = 1;
    double top = fabs(y[1] - y[0]);
    for (int k = 2; k < 4; k++) {
        double v = fabs(y[k] - y[k - 1]);
        if (v > top) top = v, best = k;
    }
    PyObject *a = xo[best - 1], *b = xo[best];
    double va = PyFloat_AS_DOUBLE(a), vb = PyFloat_AS_DOUBLE(b);
    PyObject *lo = vb < va ? b : a, *hi = vb > va ? b : a; /* min(a, b), max(a, b) */
    return PyTuple_Pack(2, lo, hi);
}

/* min_max(values) -> (min(values), max(values)) or None

   Python's min() and max() of a list of floats in one pass, the objects themselves: the first value, replaced
   by each later one below it (min: item < current) or above it (max: item > current), so NaN behaves as
   there. None where the builtins must say it (an empty list, a value that is not an exact float). */
static PyObject *min_max(PyObject *self, PyObject *arg) {
    if (need_list(arg, "values")) return NULL;
    Py_ssize_t n = PyList_GET_SIZE(arg);
    if (n == 0) Py_RETURN_NONE;
    PyObject *lo = PyList_GET_ITEM(arg, 0), *hi = lo;
    if (!PyFloat_CheckExact(lo)) Py_RETURN_NONE;
    double vlo = PyFloat_AS_DOUBLE(lo), vhi = vlo;
    for (Py_ssize_t k = 1; k < n; k++) {
        PyObject *o = PyList_GET_ITEM(arg, k);
        if (!PyFloat_CheckExact(o)) Py_RETURN_NONE;
        double v = PyFloat_AS_DOUBLE(o);
        if (v < vlo) vlo = v, lo = o;
        if (v > vhi) vhi = v, hi = o;
    }
    return PyTuple_Pack(2, lo, hi);
}

/* Append n references to item at the end of list. */
static int append_repeated(PyObject *list, PyObject *item, Py_ssize_t n) {
    for (Py_ssize_t k = 0; k < n; k++)
        if (PyList_Append(list, item)) return -1;
    return 0;
}

/* put_repeated(chunks, item, n, chunk) -> None

   chunked.Chunked._put([item] * n) on the chunk lists ``chunks`` (each holding at most ``chunk``): into the last
   one if they all fit there, else filling it and new ones in turn (a run's record in every slot it stands
   for: ground_profile.SensedProfile.extend_columns, map_snapshots.MapSnapshots.extend_run). The caller counts
   the n. */
static PyObject *put_repeated(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "put_repeated takes 4 arguments");
        return NULL;
    }
    PyObject *chunks = args[0], *item = args[1];
    if (need_list(chunks, "chunks")) return NULL;
    Py_ssize_t n = PyLong_AsSsize_t(args[2]), chunk = PyLong_AsSsize_t(args[3]);
    if (PyErr_Occurred()) return NULL;
    if (n < 0 || chunk <= 0) {
        PyErr_SetString(PyExc_ValueError, "put_repeated: needs n >= 0 and chunk > 0");
        return NULL;
    }
    Py_ssize_t count = PyList_GET_SIZE(chunks);
    PyObject *last = count ? PyList_GET_ITEM(chunks, count - 1) : NULL;
    if (last != NULL && need_list(last, "the last chunk")) return NULL;
    if (last != NULL && PyList_GET_SIZE(last) + n <= chunk) { /* they fit in the last chunk (most runs) */
        if (append_repeated(last, item, n)) return NULL;
        Py_RETURN_NONE;
    }
    Py_ssize_t i = 0;
    while (i < n) {
        if (last == NULL || PyList_GET_SIZE(last) >= chunk) {
            PyObject *fresh = PyList_New(0);
            if (fresh == NULL) return NULL;
            int rc = PyList_Append(chunks, fresh);
            Py_DECREF(fresh);
            if (rc) return NULL;
            last = fresh; /* (held by chunks) */
        }
        Py_ssize_t j = i + chunk - PyList_GET_SIZE(last);
        if (j > n) j = n;
        if (append_repeated(last, item, j - i)) return NULL;
        i = j;
    }
    Py_RETURN_NONE;
}

/* bisect.bisect_left / bisect_right on a list of exact floats (-1: an item that is not one, read). */
static Py_ssize_t bisect_floats(PyObject *xs, double v, int right) {
    Py_ssize_t a = 0, b = PyList_GET_SIZE(xs);
    while (a < b) {
        Py_ssize_t mid = a + (b - a) / 2;
        PyObject *o = PyList_GET_ITEM(xs, mid);
        if (!PyFloat_CheckExact(o)) return -1;
        double m = PyFloat_AS_DOUBLE(o);
        if (right ? v < m : !(m < v)) b = mid; /* bisect_right: x < a[mid]; bisect_left: not a[mid] < x */
        else a = mid + 1;
    }
    return a;
}

static PyObject *fsum_function = NULL; /* math.fsum, imported once */

/* math.fsum of zs[from:from+count] sorted (a stable insertion sort: no NaN, so Python's sorted order), its
   lowest and highest left out: the trimmed sum step_judge._verdict's early verdict takes (the division its
   own). 0 and *out set, 1 where it cannot mirror sorted() (a value not an exact float, or NaN), -1 error. */
static int trimmed_fsum(PyObject *zs, Py_ssize_t from, Py_ssize_t count, double *out) {
    PyObject *v[64];
    if (count < 3 || count > 64) return 1;
    for (Py_ssize_t k = 0; k < count; k++) {
        PyObject *o = PyList_GET_ITEM(zs, from + k);
        if (!PyFloat_CheckExact(o) || PyFloat_AS_DOUBLE(o) != PyFloat_AS_DOUBLE(o)) return 1;
        Py_ssize_t t = k;
        while (t > 0 && PyFloat_AS_DOUBLE(o) < PyFloat_AS_DOUBLE(v[t - 1])) {
            v[t] = v[t - 1];
            t--;
        }
        v[t] = o;
    }
    PyObject *middle = PyList_New(count - 2);
    if (middle == NULL) return -1;
    for (Py_ssize_t k = 1; k < count - 1; k++) {
        Py_INCREF(v[k]);
        PyList_SET_ITEM(middle, k - 1, v[k]);
    }
    if (fsum_function == NULL) {
        PyObject *math = PyImport_ImportModule("math");
        if (math == NULL) {
            Py_DECREF(middle);
            return -1;
        }
        fsum_function = PyObject_GetAttrString(math, "fsum");
        Py_DECREF(math);
        if (fsum_function == NULL) {
            Py_DECREF(middle);
            return -1;
        }
    }
    PyObject *sum = PyObject_CallOneArg(fsum_function, middle);
    Py_DECREF(middle);
    if (sum == NULL) return -1;
    *out = PyFloat_AsDouble(sum);
    Py_DECREF(sum);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

/* early_verdict(xs, zs, lo, hi, x, near, far, dropout, known, stretch, level, k, early) -> False, None or True

   The start of step_judge.StepJudge._verdict for the proposal (lo, hi) [m] after a sample at x, the heights
   zs at the sorted xs: the judged window w (``near`` = CONFIRM_WINDOW while x lies within it of the
   proposal, else ``StepJudge.window``: near / (1 - min(dropout, 0.5)), at most ``far`` = MAX_CONFIRM_WINDOW,
   with min()'s choices), the index ranges i0, i1 (within w) and first, last (the splits in the
   bracket), the known tread's end ``known`` (None: none) and the stretch of scanned ground (a, b) holding
   the proposal (None: no cover); where the heights on a side are fewer than k + 2 and neither the known
   tread nor a hole is in reach, its early verdict on e = min(k, first - i0, i1 - last) heights a side:
   False (wait) under ``early`` heights, else None (no step) if the trimmed means of the e heights either
   side differ by under level / 2, else False. True: not decided here, the Python code goes on (the known
   tread's case, a short tread by a hole, the full verdict, or values it cannot mirror). */
static PyObject *early_verdict(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 13) {
        PyErr_SetString(PyExc_TypeError, "early_verdict takes 13 arguments");
        return NULL;
    }
    PyObject *xs = args[0], *zs = args[1], *known = args[8], *stretch = args[9];
    if (need_list(xs, "xs") || need_list(zs, "zs")) return NULL;
    double lo, hi, x, near, far, dropout, level, known_x = 0.0, a = 0.0, b = 0.0;
    if (as_double(args[2], &lo) || as_double(args[3], &hi) || as_double(args[4], &x) ||
        as_double(args[5], &near) || as_double(args[6], &far) || as_double(args[7], &dropout) ||
        as_double(args[10], &level))
        return NULL;
    if (known != Py_None && as_double(known, &known_x)) return NULL;
    if (stretch != Py_None) {
        if (!PyTuple_Check(stretch) || PyTuple_GET_SIZE(stretch) != 2) {
            PyErr_SetString(PyExc_TypeError, "early_verdict: stretch must be None or a pair");
            return NULL;
        }
        if (as_double(PyTuple_GET_ITEM(stretch, 0), &a) || as_double(PyTuple_GET_ITEM(stretch, 1), &b)) return NULL;
    }
    Py_ssize_t k = PyLong_AsSsize_t(args[11]), early = PyLong_AsSsize_t(args[12]);
    if (PyErr_Occurred()) return NULL;
    if (PyList_GET_SIZE(zs) != PyList_GET_SIZE(xs)) Py_RETURN_TRUE;
    double w = near;
    if (!(lo - near <= x && x <= hi + near)) { /* StepJudge.window */
        double lost = 0.5 < dropout ? 0.5 : dropout; /* min(dropout, 0.5) */
        w = near / (1.0 - lost);
        if (far < w) w = far; /* min(..., MAX_CONFIRM_WINDOW) */
    }
    Py_ssize_t i0 = bisect_floats(xs, lo - w, 0), i1 = bisect_floats(xs, hi + w, 1);
    Py_ssize_t first = bisect_floats(xs, lo, 1), last = bisect_floats(xs, hi, 0);
    if (i0 < 0 || i1 < 0 || first < 0 || last < 0) Py_RETURN_TRUE;
    if (known != Py_None && lo - w < known_x && known_x <= hi && first - i0 < k + 2) Py_RETURN_TRUE;
    if (stretch != Py_None) {
        Py_ssize_t sa = bisect_floats(xs, a, 0), sb = bisect_floats(xs, b, 1);
        if (sa < 0 || sb < 0) Py_RETURN_TRUE;
        if (sa > i0) i0 = sa;
        if (sb < i1) i1 = sb;
        if ((first - i0 < k + 2 && a > lo - w) || (i1 - last < k + 2 && b < hi + w)) Py_RETURN_TRUE;
    }
    if (!(first - i0 < k + 2 || i1 - last < k + 2)) Py_RETURN_TRUE; /* enough heights: the full verdict */
    Py_ssize_t e = k;
    if (first - i0 < e) e = first - i0;
    if (i1 - last < e) e = i1 - last;
    if (e < early) Py_RETURN_FALSE;
    if (last + e > PyList_GET_SIZE(zs) || first - e < 0) Py_RETURN_TRUE; /* (slices past the ends: Python's) */
    double ahead, behind;
    int rc = trimmed_fsum(zs, last, e, &ahead);
    if (rc == 0) rc = trimmed_fsum(zs, first - e, e, &behind);
    if (rc < 0) return NULL;
    if (rc > 0) Py_RETURN_TRUE;
    double diff = fabs(ahead / (double)(e - 2) - behind / (double)(e - 2));
    if (diff < 0.5 * level) Py_RETURN_NONE; /* plainly no step: free the ground at once */
    Py_RETURN_FALSE;
}

/* best_split(xs, zs, i0, first, last, k, centre) -> (j, jumps) or None

   step_judge._best_split over the splits first..last (a range): the prefix sums of zs[i0:last + k] (from
   0.0, left to right, as [0.0, *accumulate(...)]), each split t's difference of the means of the k heights
   either side, |(S[t+k] - S[t]) - (S[t] - S[t-k])| / k [m], and the split of the largest (max(): the first,
   NaN never larger), the one nearest ``centre`` [m] among equal ones (min() of |(x[j-1] + x[j]) / 2 -
   centre|: the first). None where the Python code must say it (an index out of the lists, a value that is not
   an exact float, no split equal to the largest: a NaN). */
static PyObject *best_split(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 7) {
        PyErr_SetString(PyExc_TypeError, "best_split takes 7 arguments");
        return NULL;
    }
    PyObject *xs = args[0], *zs = args[1];
    if (need_list(xs, "xs") || need_list(zs, "zs")) return NULL;
    Py_ssize_t i0 = PyLong_AsSsize_t(args[2]), first = PyLong_AsSsize_t(args[3]), last = PyLong_AsSsize_t(args[4]),
               k = PyLong_AsSsize_t(args[5]);
    if (PyErr_Occurred()) return NULL;
    double centre;
    if (as_double(args[6], &centre)) return NULL;
    Py_ssize_t nz = PyList_GET_SIZE(zs);
    if (k <= 0 || i0 < 0 || first > last || first - i0 - k < 0 || last + k > nz || first < 1 ||
        last >= PyList_GET_SIZE(xs))
        Py_RETURN_NONE;
    Py_ssize_t count = last + k - i0; /* the heights summed */
    double *sums = PyMem_Malloc(sizeof(double) * (size_t)(count + 1));
    if (sums == NULL) return PyErr_NoMemory();
    sums[0] = 0.0;
    for (Py_ssize_t m = 0; m < count; m++) {
        PyObject *o = PyList_GET_ITEM(zs, i0 + m);
        if (!PyFloat_CheckExact(o)) {
            PyMem_Free(sums);
            Py_RETURN_NONE;
        }
        /* accumulate's first value is the height itself (0.0 + -0.0 would be 0.0): the same from then on */
        sums[m + 1] = m == 0 ? PyFloat_AS_DOUBLE(o) : sums[m] + PyFloat_AS_DOUBLE(o);
    }
    Py_ssize_t n = last - first + 1;
    PyObject *jumps = PyList_New(n);
    if (jumps == NULL) {
        PyMem_Free(sums);
        return NULL;
    }
    double top = 0.0, kd = (double)k;
    for (Py_ssize_t u = 0; u < n; u++) {
        Py_ssize_t t = first - i0 + u;
        double v = fabs((sums[t + k] - sums[t]) - (sums[t] - sums[t - k])) / kd;
        PyObject *f = PyFloat_FromDouble(v);
        if (f == NULL) {
            PyMem_Free(sums);
            Py_DECREF(jumps);
            return NULL;
        }
        PyList_SET_ITEM(jumps, u, f);
        if (u == 0 || v > top) top = v;
    }
    PyMem_Free(sums);
    Py_ssize_t best = -1, ties = 0;
    double near = 0.0;
    for (Py_ssize_t u = 0; u < n; u++) {
        if (PyFloat_AS_DOUBLE(PyList_GET_ITEM(jumps, u)) != top) continue;
        Py_ssize_t j = first + u;
        PyObject *a = PyList_GET_ITEM(xs, j - 1), *b = PyList_GET_ITEM(xs, j);
        if (!PyFloat_CheckExact(a) || !PyFloat_CheckExact(b)) {
            Py_DECREF(jumps);
            Py_RETURN_NONE;
        }
        double key = fabs(0.5 * (PyFloat_AS_DOUBLE(a) + PyFloat_AS_DOUBLE(b)) - centre);
        if (ties == 0 || key < near) near = key, best = j;
        ties++;
    }
    if (ties == 0) { /* (the largest is NaN: min() of no ties raises, in Python) */
        Py_DECREF(jumps);
        Py_RETURN_NONE;
    }
    return Py_BuildValue("(nN)", best, jumps);
}

/* An interval (a, b) [m] of the local refresh of M. */
typedef struct {
    double a, b;
} Span;

/* A 2-tuple of exact floats, neither NaN, as a Span (0), or 1 where it is not one. */
static int as_span(PyObject *o, Span *out) {
    if (!PyTuple_Check(o) || PyTuple_GET_SIZE(o) != 2) return 1;
    PyObject *a = PyTuple_GET_ITEM(o, 0), *b = PyTuple_GET_ITEM(o, 1);
    if (!PyFloat_CheckExact(a) || !PyFloat_CheckExact(b)) return 1;
    out->a = PyFloat_AS_DOUBLE(a), out->b = PyFloat_AS_DOUBLE(b);
    return (out->a != out->a || out->b != out->b) ? 1 : 0;
}

/* A growing array of spans (Python's list of intervals). */
typedef struct {
    Span *at;
    Py_ssize_t n, cap;
} Spans;

static int push(Spans *v, double a, double b) {
    if (v->n == v->cap) {
        Py_ssize_t cap = v->cap ? 2 * v->cap : 16;
        Span *at = PyMem_Realloc(v->at, sizeof(Span) * (size_t)cap);
        if (at == NULL) {
            PyErr_NoMemory();
            return -1;
        }
        v->at = at, v->cap = cap;
    }
    v->at[v->n].a = a, v->at[v->n].b = b;
    v->n++;
    return 0;
}

/* Merge spans sorted by start where they touch or overlap (intervals.merge_sorted), in place. */
static void merge_spans(Spans *v) {
    Py_ssize_t n = 0;
    for (Py_ssize_t k = 0; k < v->n; k++) {
        Span p = v->at[k];
        if (n && p.a <= v->at[n - 1].b) {
            if (p.b > v->at[n - 1].b) v->at[n - 1].b = p.b;
        } else
            v->at[n++] = p;
    }
    v->n = n;
}

/* refresh(m, starts, ends, lo, hi, r, band_starts, band_ends, pending) -> True, False or None

   ground_map.GroundMap._refresh on [lo, hi] [m] (padded already): the scanned intervals (the cover's
   ``starts`` and ``ends``) that meet [lo - r, hi + r] (``Cover.overlapping``), each eroded by r and clipped
   to [lo, hi] (max(a + r, lo), min(b - r, hi), kept where a <= b), less the interiors of the bands near
   (``GroundMap._bands_near``: the confirmed ones of the cover ``band_starts``, ``band_ends`` that meet
   [lo, hi], with the proposals ``pending`` (x_lo, x_hi) widened by r that reach it, sorted and merged;
   ``intervals.subtract``), spliced into M (the list ``m`` of (a, b) tuples) on [lo, hi] as
   ``map_cover.splice`` does (the pieces of M cut at lo and hi kept, touching pieces joined, M left as it was
   if equal). True if M changed. None, with nothing changed, where the Python code must do it (a value that
   is not an exact float or is NaN, an interval that is not a pair, a cover's lists of unequal lengths). */
static PyObject *refresh(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 9) {
        PyErr_SetString(PyExc_TypeError, "refresh takes 9 arguments");
        return NULL;
    }
    PyObject *m = args[0], *starts = args[1], *ends = args[2], *band_starts = args[6], *band_ends = args[7],
             *pending = args[8];
    if (need_list(m, "m") || need_list(starts, "starts") || need_list(ends, "ends") ||
        need_list(band_starts, "band_starts") || need_list(band_ends, "band_ends") || need_list(pending, "pending"))
        return NULL;
    double lo, hi, r;
    if (as_double(args[3], &lo) || as_double(args[4], &hi) || as_double(args[5], &r)) return NULL;
    if (lo != lo || hi != hi || r != r || PyList_GET_SIZE(starts) != PyList_GET_SIZE(ends) ||
        PyList_GET_SIZE(band_starts) != PyList_GET_SIZE(band_ends))
        Py_RETURN_NONE;
    Spans eroded = {NULL, 0, 0}, cut = {NULL, 0, 0}, merged = {NULL, 0, 0}, bands = {NULL, 0, 0};
    PyObject *result = NULL;
    /* Cover.overlapping(lo - r, hi + r): from the first interval ending at or after lo - r to the last
       starting at or before hi + r */
    Py_ssize_t i = bisect_floats(ends, lo - r, 0), j = bisect_floats(starts, hi + r, 1);
    if (i < 0 || j < 0) goto python;
    for (Py_ssize_t k = i; k < j; k++) {
        PyObject *ao = PyList_GET_ITEM(starts, k), *bo = PyList_GET_ITEM(ends, k);
        if (!PyFloat_CheckExact(ao) || !PyFloat_CheckExact(bo)) goto python;
        double a = PyFloat_AS_DOUBLE(ao) + r, b = PyFloat_AS_DOUBLE(bo) - r;
        if (a != a || b != b) goto python;
        if (lo > a) a = lo; /* max(a + r, lo) */
        if (hi < b) b = hi; /* min(b - r, hi) */
        if (a <= b && push(&eroded, a, b)) goto error;
    }
    /* the bands near (GroundMap._bands_near): the confirmed ones meeting [lo, hi], then the proposals' */
    i = bisect_floats(band_ends, lo, 0), j = bisect_floats(band_starts, hi, 1);
    if (i < 0 || j < 0) goto python;
    for (Py_ssize_t k = i; k < j; k++) {
        PyObject *ao = PyList_GET_ITEM(band_starts, k), *bo = PyList_GET_ITEM(band_ends, k);
        if (!PyFloat_CheckExact(ao) || !PyFloat_CheckExact(bo)) goto python;
        if (PyFloat_AS_DOUBLE(ao) != PyFloat_AS_DOUBLE(ao) || PyFloat_AS_DOUBLE(bo) != PyFloat_AS_DOUBLE(bo))
            goto python;
        if (push(&bands, PyFloat_AS_DOUBLE(ao), PyFloat_AS_DOUBLE(bo))) goto error;
    }
    Py_ssize_t confirmed = bands.n;
    for (Py_ssize_t k = 0; k < PyList_GET_SIZE(pending); k++) {
        Span p;
        if (as_span(PyList_GET_ITEM(pending, k), &p)) goto python;
        double a = p.a - r, b = p.b + r; /* inhibited_band */
        if (a != a || b != b) goto python;
        if (a <= hi && b >= lo && push(&bands, a, b)) goto error;
    }
    if (bands.n > confirmed) { /* merge_sorted(sorted(confirmed + pending)): tuples sort by start, then end */
        for (Py_ssize_t k = 1; k < bands.n; k++) {
            Span p = bands.at[k];
            Py_ssize_t t = k;
            while (t > 0 && (p.a < bands.at[t - 1].a || (p.a == bands.at[t - 1].a && p.b < bands.at[t - 1].b))) {
                bands.at[t] = bands.at[t - 1];
                t--;
            }
            bands.at[t] = p;
        }
        merge_spans(&bands);
    }
    Spans *fresh = &eroded;
    Py_ssize_t nb = bands.n;
    if (nb > 0) { /* intervals.subtract(eroded, bands) */
        Span *cuts = bands.at;
        Py_ssize_t j0 = 0;
        for (Py_ssize_t k = 0; k < eroded.n; k++) {
            double c = eroded.at[k].a, e = eroded.at[k].b;
            while (j0 < nb && cuts[j0].b <= c) j0++;
            double low = c;
            for (Py_ssize_t t = j0; t < nb && cuts[t].a < e && low <= e; t++) {
                double a = cuts[t].a, b = cuts[t].b;
                if (a < b) {
                    if (a >= low && push(&cut, low, a)) goto error;
                    if (b > low) low = b; /* max(low, b) */
                }
            }
            if (low <= e && push(&cut, low, e)) goto error;
        }
        fresh = &cut;
    }
    /* map_cover.splice(m, lo, hi, fresh): i0 the first interval of M starting at or after lo (or the one
       before if it reaches lo), j0 the first starting after hi */
    Py_ssize_t size = PyList_GET_SIZE(m), a0 = 0, b0 = size;
    Span item;
    while (a0 < b0) { /* bisect_left(m, (lo,)): (a, b) < (lo,) is a < lo */
        Py_ssize_t mid = a0 + (b0 - a0) / 2;
        if (as_span(PyList_GET_ITEM(m, mid), &item)) goto python;
        if (item.a < lo) a0 = mid + 1;
        else b0 = mid;
    }
    Py_ssize_t s0 = a0;
    if (s0 > 0) {
        if (as_span(PyList_GET_ITEM(m, s0 - 1), &item)) goto python;
        if (item.b >= lo) s0--;
    }
    a0 = 0, b0 = size;
    while (a0 < b0) { /* bisect_right(m, (hi, inf)): (hi, inf) < (a, b) is hi < a */
        Py_ssize_t mid = a0 + (b0 - a0) / 2;
        if (as_span(PyList_GET_ITEM(m, mid), &item)) goto python;
        if (hi < item.a) b0 = mid;
        else a0 = mid + 1;
    }
    Py_ssize_t s1 = a0;
    Span first = {0.0, 0.0}, last = {0.0, 0.0};
    if (s0 < s1 && (as_span(PyList_GET_ITEM(m, s0), &first) || as_span(PyList_GET_ITEM(m, s1 - 1), &last)))
        goto python;
    /* the pieces: M's cut at lo, the fresh ones, M's cut at hi; merged where they touch */
    Span head = {first.a, lo}, tail = {hi, last.b};
    int with_head = s0 < s1 && first.a < lo, with_tail = s0 < s1 && last.b > hi;
    for (Py_ssize_t k = -1; k <= fresh->n; k++) {
        Span p;
        if (k == -1) {
            if (!with_head) continue;
            p = head;
        } else if (k == fresh->n) {
            if (!with_tail) continue;
            p = tail;
        } else
            p = fresh->at[k];
        if (merged.n && p.a <= merged.at[merged.n - 1].b) {
            if (p.b > merged.at[merged.n - 1].b) merged.at[merged.n - 1].b = p.b;
        } else if (push(&merged, p.a, p.b))
            goto error;
    }
    /* m[s0:s1] == merged: M unchanged */
    int same = s1 - s0 == merged.n;
    for (Py_ssize_t k = 0; same && k < merged.n; k++) {
        if (as_span(PyList_GET_ITEM(m, s0 + k), &item)) goto python;
        same = item.a == merged.at[k].a && item.b == merged.at[k].b;
    }
    if (same) {
        result = Py_False;
        Py_INCREF(result);
        goto done;
    }
    PyObject *fresh_list = PyList_New(merged.n);
    if (fresh_list == NULL) goto error;
    for (Py_ssize_t k = 0; k < merged.n; k++) {
        PyObject *t = Py_BuildValue("(dd)", merged.at[k].a, merged.at[k].b);
        if (t == NULL) {
            Py_DECREF(fresh_list);
            goto error;
        }
        PyList_SET_ITEM(fresh_list, k, t);
    }
    int rc = PyList_SetSlice(m, s0, s1, fresh_list);
    Py_DECREF(fresh_list);
    if (rc) goto error;
    result = Py_True;
    Py_INCREF(result);
    goto done;
python:
    result = Py_None;
    Py_INCREF(result);
    goto done;
error:
    result = NULL;
done:
    PyMem_Free(eroded.at);
    PyMem_Free(cut.at);
    PyMem_Free(merged.at);
    PyMem_Free(bands.at);
    return result;
}

static PyMethodDef methods[] = {
    {"plain_run", (PyCFunction)(void (*)(void))plain_run, METH_FASTCALL,
     "map_batch.run_end's loop over plain readings (see maps.c)"},
    {"snapshots_due", (PyCFunction)(void (*)(void))snapshots_due, METH_FASTCALL,
     "map_log.MapLog.run's loop: the readings after which a snapshot is due (see maps.c)"},
    {"merge_points", (PyCFunction)(void (*)(void))merge_points, METH_FASTCALL,
     "map_points.SortedPoints.insert_many on the live tail (see maps.c)"},
    {"noise_take", (PyCFunction)(void (*)(void))noise_take, METH_FASTCALL,
     "noise_gauge.NoiseGauge._take for add_many and peek (see maps.c)"},
    {"jump_bracket", (PyCFunction)(void (*)(void))jump_bracket, METH_FASTCALL,
     "map_equations.jump_bracket on the last four samples (see maps.c)"},
    {"min_max", (PyCFunction)min_max, METH_O, "(min(values), max(values)) of a list of floats (see maps.c)"},
    {"put_repeated", (PyCFunction)(void (*)(void))put_repeated, METH_FASTCALL,
     "chunked.Chunked._put([item] * n) (see maps.c)"},
    {"early_verdict", (PyCFunction)(void (*)(void))early_verdict, METH_FASTCALL,
     "the start of step_judge.StepJudge._verdict: its early verdict (see maps.c)"},
    {"best_split", (PyCFunction)(void (*)(void))best_split, METH_FASTCALL,
     "step_judge._best_split: the split whose sides' means differ most (see maps.c)"},
    {"refresh", (PyCFunction)(void (*)(void))refresh, METH_FASTCALL,
     "ground_map.GroundMap._refresh: M recomputed on a window and spliced in (see maps.c)"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_c_maps", "The map path's loops in C (maps.c).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__c_maps(void) { return PyModule_Create(&module); }
