/* The swing searches of §4(c) in C (issue 9): the candidate half swings of swing.lift_path and swing.land_path,
 * in the order they try them, each checked on its 60 samples against the sensed ground, the leg's reach along
 * the planned hip and the joint limits; for swing_legs.SwingLegs._lift (both of its lift_path calls) and _land,
 * with their glue (the ground's tops, the apex, whether the sole starts grounded), returning the first candidate
 * that fits as the SwingPath the Python search returns, bit for bit. Also SwingPath.state.
 *
 * Computed exactly as the Python does (the same IEEE operations in the same order; setup.py forbids fused
 * multiply-adds): the candidates' quintics (quintic.Quintic.between: Python's h**3.0 is libm's pow), the sample
 * times (swing_search.sample_times), the sole's samples (quintic.Profile.position), the clearance over the sensed
 * ground (the reference's Ground.clears, tests/swing_reference.py, point by point) and the ground's tops
 * (Ground.top). Not computed so: the planned hip at the samples (eq 3's cosh and sinh: numpy's are SIMD versions
 * that differ from libm's in the last bit on this CPU). The hip here comes from libm's exp, and a decision on it
 * is taken only where it holds for every hip within `hip_err` of it (at least 1e-9 m: swing_bounds.lipm_range's
 * widening, a million times what the two differ by): the reach distances with that margin, the joint limits only
 * by the bounds of leg_bounds.LegBounds (_bounds_of, box_bounds: libm's acos, atan2, atan, as Python's math
 * module calls) on the samples' distances, directions and hips widened by it. A candidate not decided so (a
 * distance within the margin of the reach's ends, joint bounds that say nothing) is handed back undecided and the
 * Python search decides it (swing_search._Search.fits: numpy's hip, the exact IK); a call the kernel cannot take
 * (a number not finite, the ground unsorted, times linspace would not sort, a look outside the ground's window)
 * returns None, and the Python search runs instead.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SAMPLES 60
#define TOUCH 0.001     /* swing_search._TOUCH [m] */
#define OBSTACLE 0.002  /* swing._OBSTACLE [m] */
#define EPS 1e-9        /* swing_bounds.EPS [m] */
#define REL 1e-12       /* swing_bounds.REL [-] */
#define JUNCTION 1.6    /* swing._JUNCTION [-] */
#define RUN_ON 0.1      /* swing._RUN_ON [s] */
#define ANGLE_MARGIN 1e-6   /* leg_bounds._ANGLE_MARGIN [rad] */
#define LENGTH_MARGIN 1e-10 /* leg_bounds._LENGTH_MARGIN [m] */
#define IK_TOL 1e-9         /* leg_ik._TOL [m] */
#define PI 3.141592653589793 /* math.pi */

enum { UNDECIDED = 0, FITS = 1, NONE_FITS = 2 };       /* a search's answers (with the candidate's index) */
enum { NO = 0, YES = 1, ASK = 2, DECLINE = 3 };         /* a candidate's verdict (ASK: the Python decides it) */

static const double RISES[4] = {1.0, 0.8, 0.6, 0.4};             /* swing.lift_path's */
static const double LEADS[5] = {0.0, 0.3, 0.5, 0.7, 0.9};
static const double FALLS[5] = {1.0, 0.8, 0.6, 0.45, 0.3};       /* swing.land_path's, in the air */
static const double FALLS_GROUNDED[3] = {0.5, 0.4, 0.3};         /* ... and from a sole at rest on its tread */
static const double OVERLAPS[5] = {1.0, 0.7, 0.5, 0.3, 0.0};

typedef struct {
    double t0, t1, c[6];
} Piece; /* quintic.Quintic */

typedef struct {
    Piece p[2];
    int n;
} Prof; /* quintic.Profile of one or two pieces */

static int all_finite(const double *v, int n) {
    for (int k = 0; k < n; k++)
        if (!isfinite(v[k])) return 0;
    return 1;
}

/* Python's max(a, b) and min(a, b) for floats: the first unless the second compares greater (less). */
static double py_max(double a, double b) { return b > a ? b : a; }
static double py_min(double a, double b) { return b < a ? b : a; }

/* quintic.Quintic.between: the quintic from state a at t0 to state b at t1 (a constant if t1 <= t0), the same
 * operations in the same order (Python's h**3.0 is libm's pow). 0 where the Python raises (a power that
 * underflows to zero) or a coefficient is not finite: such a candidate goes to the Python. */
static int between(double t0, double t1, const double a[3], const double b[3], Piece *q) {
    double h = t1 - t0;
    if (h <= 0.0) {
        q->t0 = t0;
        q->t1 = t0;
        q->c[0] = b[0];
        q->c[1] = q->c[2] = q->c[3] = q->c[4] = q->c[5] = 0.0;
        return isfinite(b[0]) && isfinite(t0);
    }
    double p0 = a[0], v0 = a[1], a0 = a[2], p1 = b[0], v1 = b[1], a1 = b[2];
    double dp = p1 - p0;
    double d3 = 2.0 * pow(h, 3.0), d4 = 2.0 * pow(h, 4.0), d5 = 2.0 * pow(h, 5.0);
    if (d3 == 0.0 || d4 == 0.0 || d5 == 0.0 || !isfinite(d3) || !isfinite(d4) || !isfinite(d5)) return 0;
    double c3 = (20.0 * dp - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h * h) / d3;
    double c4 = (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h * h) / d4;
    double c5 = (12.0 * dp - 6.0 * (v1 + v0) * h + (a1 - a0) * h * h) / d5;
    q->t0 = t0;
    q->t1 = t1;
    q->c[0] = p0;
    q->c[1] = v0;
    q->c[2] = a0 / 2.0;
    q->c[3] = c3;
    q->c[4] = c4;
    q->c[5] = c5;
    for (int k = 0; k < 6; k++)
        if (!isfinite(q->c[k])) return 0;
    return isfinite(t0) && isfinite(t1);
}

/* quintic._horner at tau: the p of Quintic.state, the same Horner steps in the same order. */
static double horner(double tau, const double c[6]) {
    double p = tau * c[5];
    p += c[4];
    p *= tau;
    p += c[3];
    p *= tau;
    p += c[2];
    p *= tau;
    p += c[1];
    p *= tau;
    p += c[0];
    return p;
}

/* quintic.Profile.position_sorted at sorted times ts: piece 2 takes the times >= its start, each time clamped
 * into its piece (np.maximum / np.minimum as Python's max and min choose for numbers). */
static void positions(const Prof *f, const double *ts, double *out) {
    for (int i = 0; i < SAMPLES; i++) {
        const Piece *q = (f->n > 1 && ts[i] >= f->p[1].t0) ? &f->p[1] : &f->p[0];
        double m = q->t0 > ts[i] ? q->t0 : ts[i];
        m = q->t1 < m ? q->t1 : m;
        out[i] = horner(m - q->t0, q->c);
    }
}

/* swing_search.sample_times: np.linspace(t0, t1, 60) as k * step + t0, the last t1. 0 if the step is not a
 * finite positive number or the times would not be sorted (the Python takes those: Profile.position's masks). */
static int sample_times(double t0, double t1, double *ts) {
    double step = (t1 - t0) / (SAMPLES - 1);
    if (!(step > 0.0) || !isfinite(step)) return 0;
    for (int k = 0; k < SAMPLES; k++) ts[k] = (double)k * step + t0;
    if (!(ts[SAMPLES - 2] <= t1)) return 0;
    ts[SAMPLES - 1] = t1;
    return 1;
}

/* The sensed ground of one search (swing_search.Ground): points sorted by x, and the sole's half length; every
 * sensed point with lo <= x <= hi (the window the caller took from the map: narrower than the Python search's,
 * enough for most searches). A look outside it sets `outside`: the kernel then declines the call. */
typedef struct {
    const double *x, *z;
    Py_ssize_t n;
    double d, lo, hi;
    int outside;
} Ground;

/* Are the points in [u, v] all in the ground's window? (else it is marked outside) */
static int covers(Ground *g, double u, double v) {
    if (u >= g->lo && v <= g->hi) return 1;
    g->outside = 1;
    return 0;
}

/* bisect.bisect_left / bisect_right on the sorted x. */
static Py_ssize_t bisect_left(const Ground *g, double v) {
    Py_ssize_t lo = 0, hi = g->n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (g->x[mid] < v) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static Py_ssize_t bisect_right(const Ground *g, double v) {
    Py_ssize_t lo = 0, hi = g->n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (v < g->x[mid]) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

/* swing_search.Ground.top: the highest sensed point with lo <= x <= hi (-inf: none), Python's max over them. */
static double ground_top(Ground *g, double lo, double hi) {
    if (!covers(g, lo, hi)) return NAN;
    Py_ssize_t i = bisect_left(g, lo), j = bisect_right(g, hi);
    if (j <= i) return -INFINITY;
    double top = g->z[i];
    for (Py_ssize_t k = i + 1; k < j; k++)
        if (g->z[k] > top) top = g->z[k];
    return top;
}

/* One search's fixed numbers: the times, the ground, the obstacle height, margin and foothold, the hip at the
 * samples (computed when first asked for), the legs' joint-limit numbers and the support foot. */
typedef struct {
    Ground *g;
    double ts[SAMPLES];
    double above, margin, foothold;
    double *need;          /* (n,) room for what the points of a candidate's window ask (see need_of) */
    Py_ssize_t *queue;     /* (n,) room for clears' sliding maximum */
    int hip_done;          /* the hip at the samples computed (1), not computable (-1), or not yet (0) */
    double hx[SAMPLES], hz[SAMPLES], hip_err;
    const double *hip_args; /* the planned hip's 15 numbers (see hip_at) */
    const double *legs;    /* the joint-limit bounds' numbers (see joints_surely), or NULL */
    double foot_x, foot_z; /* the support foot [m] */
} Search;

/* What sensed point k asks of a sole over it (Ground.clears): its height plus the margin if it is higher than
 * `above`, less _TOUCH if not, less the 1e-9 slack; nothing (-inf) under the sole standing on the foothold. */
static double need_of(const Search *s, Py_ssize_t k) {
    const Ground *g = s->g;
    if (!(fabs(g->x[k] - s->foothold) > g->d)) return -INFINITY;
    return (g->z[k] + (g->z[k] > s->above ? s->margin : -TOUCH)) - 1e-9;
}

/* swing_search.Ground.clears on the samples (sx, sz), as the reference computes it: the points of the window
 * [fl(min sx - d), fl(max sx + d)) (np.searchsorted, side left) within d of a sample (fl(px - sx) >= -d and
 * <= d, each monotone in px) and not under the standing sole ask at most its height: sz >= max(pz + lift) -
 * 1e-9, point by point (rounding is monotone, so the max and the slack's subtraction commute). The points under
 * each sample by a sliding maximum where the samples' x are monotone (their runs of points move one way), else
 * sample by sample. */
static int clears(Search *s, const double *sx, const double *sz) {
    Ground *g = s->g;
    double lo_x = sx[0], hi_x = sx[0], z_low = sz[0], d = g->d;
    int up = 1, down = 1;
    for (int i = 1; i < SAMPLES; i++) {
        if (sx[i] < lo_x) lo_x = sx[i];
        if (sx[i] > hi_x) hi_x = sx[i];
        if (sz[i] < z_low) z_low = sz[i];
        if (sx[i] < sx[i - 1]) up = 0;
        if (sx[i] > sx[i - 1]) down = 0;
    }
    if (!covers(g, lo_x - d, hi_x + d)) return 0;
    Py_ssize_t lo = bisect_left(g, lo_x - d), hi = bisect_left(g, hi_x + d), m = hi - lo;
    if (m <= 0) return 1;
    double *need = s->need, top = -INFINITY;
    for (Py_ssize_t k = 0; k < m; k++) {
        need[k] = need_of(s, lo + k);
        if (need[k] > top) top = need[k];
    }
    if (top <= z_low) return 1; /* no point asks more than the lowest sample */
    const double *x = g->x + lo;
    if (up || down) {
        Py_ssize_t *queue = s->queue, head = 0, tail = 0, a = 0, b = 0; /* indices of decreasing need */
        for (int n = 0; n < SAMPLES; n++) {
            int i = up ? n : SAMPLES - 1 - n; /* in the order of x */
            double xi = sx[i];
            while (b < m && x[b] - xi <= d) { /* the points with fl(px - x) <= d join */
                while (tail > head && need[queue[tail - 1]] <= need[b]) tail--;
                queue[tail++] = b++;
            }
            while (a < b && !(x[a] - xi >= -d)) a++; /* those with fl(px - x) < -d leave */
            while (tail > head && queue[head] < a) head++;
            if (tail > head && !(sz[i] >= need[queue[head]])) return 0;
        }
        return 1;
    }
    for (int i = 0; i < SAMPLES; i++) {
        double xi = sx[i], zi = sz[i];
        if (top <= zi) continue;
        Py_ssize_t a = 0, b = m;
        while (a < b) {
            Py_ssize_t mid = (a + b) / 2;
            if (x[mid] - xi >= -d) b = mid;
            else a = mid + 1;
        }
        for (Py_ssize_t k = a; k < m && x[k] - xi <= d; k++)
            if (!(zi >= need[k])) return 0;
    }
    return 1;
}

/* The planned hip at the sample times, swing_legs.SwingLegs._reach's hip() (eq 3 and the constraint lines,
 * blended over `blend` after t_mid, Fig 9) in its order of operations but with cosh and sinh from one libm exp
 * (numpy's are SIMD versions of their own); and hip_err [m], what its x and z may differ from numpy's by:
 * swing_bounds.lipm_range's widening of the orbit and line_range's of the lines (EPS plus REL times the terms'
 * size: at least 1e-9 m, where numpy's and these cosh and sinh differ by a few ulp of 1 + |sinh|). The hip
 * numbers (15, see read_hip): foot x, x_bar, t_c v_bar, t_bar, t_c, hold (inf: none), the line in's a_x, a_z,
 * slope, has a line out (0 or 1), its a_x, a_z, slope, t_mid, blend. 0: not computable here. */
static int hip_at(Search *s) {
    if (s->hip_done) return s->hip_done > 0;
    s->hip_done = -1;
    const double *v = s->hip_args;
    double x0 = v[0], x_bar = v[1], scale = v[2], t_bar = v[3], t_c = v[4], hold = v[5];
    double ai_x = v[6], ai_z = v[7], k_in = v[8], ao_x = v[10], ao_z = v[11], k_out = v[12];
    double t_mid = v[13], blend = v[14];
    int out = v[9] != 0.0;
    if (!(t_c > 0.0) || !isfinite(t_c)) return 0;
    int blended = out && s->ts[SAMPLES - 1] > t_mid; /* else the blend changes nothing */
    double big = 0.0, x_big = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        double t = s->ts[i];
        double th = hold < INFINITY ? (hold < t ? hold : t) : t; /* np.minimum(t, hold) */
        double tau = (th - t_bar) / t_c;
        double e = exp(tau), inv = 1.0 / e; /* cosh and sinh from one exp: within a few ulp of 1 + |sinh| */
        double x = (0.5 * (e + inv)) * x_bar;
        x += x0;
        x += (0.5 * (e - inv)) * scale;
        double z = (x - ai_x) * k_in + ai_z;
        if (blended) {
            double w;
            if (blend <= 0.0) w = t > t_mid ? 1.0 : 0.0;
            else {
                w = (t - t_mid) / blend;
                w = w > 0.0 ? w : 0.0;
                w = w < 1.0 ? w : 1.0;
            }
            double zo = (x - ao_x) * k_out + ao_z;
            zo -= z;
            zo *= ((w * 6.0 + -15.0) * w + 10.0) * (w * w * w);
            z += zo;
        }
        if (!isfinite(x) || !isfinite(z) || !isfinite(tau)) return 0;
        s->hx[i] = x;
        s->hz[i] = z;
        if (fabs(tau) > big) big = fabs(tau);
        if (fabs(x) > x_big) x_big = fabs(x);
    }
    if (!(big < 300.0)) return 0;
    double e_x = EPS + REL * (fabs(x0) + (fabs(x_bar) + fabs(scale)) * cosh(big) * (1.0 + big));
    double e_in = EPS + REL * (fabs(ai_z) + fabs(k_in) * (x_big + fabs(ai_x))) + fabs(k_in) * e_x;
    double e_z = e_in;
    if (out) {
        double e_out = EPS + REL * (fabs(ao_z) + fabs(k_out) * (x_big + fabs(ao_x))) + fabs(k_out) * e_x;
        e_z = e_in + e_out + EPS; /* between the two lines: either's error, and the blend's rounding */
    }
    s->hip_err = e_x > e_z ? e_x : e_z;
    if (!isfinite(s->hip_err)) return 0;
    s->hip_done = 1;
    return 1;
}

/* leg_bounds.LegBounds._bounds_of and _bounds_within: are the angles of a leg with hip-ankle distance in
 * [r0, r1] [m], direction ndx / ndz in [q0, q1] and lowest ndz z_low [m], its hip shifted in x by up to
 * `shift` [m] and the body pitched within [p0, p1] [rad], inside the joint limits by _ANGLE_MARGIN? True only
 * if the exact IK says so. The legs' numbers L: thigh, shank, the model's reach (min, max), the limits (less
 * and plus the slack) of hip, knee and ankle (lo, hi each), the shift, the pitch (min, max). */
static int bounds_of(const double *L, double r0, double r1, double q0, double q1, double z_low) {
    double l1 = L[0], l2 = L[1], shift = L[10], p0 = L[11], p1 = L[12];
    if (!(z_low > 0.0)) return 0;
    double dq = (shift + LENGTH_MARGIN) / z_low;
    double q_low = q0 - dq - 1e-12 * fabs(q0), q_high = q1 + dq + 1e-12 * fabs(q1);
    double r_bent = r0 - shift - LENGTH_MARGIN, r_straight = r1 + shift + LENGTH_MARGIN;
    if (!(L[2] - IK_TOL <= r_bent && r_straight <= L[3] + IK_TOL)) return 0;
    double c = (r_straight * r_straight - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    c = c > -1.0 ? c : -1.0;
    double knee_s = acos(c < 1.0 ? c : 1.0);
    double alpha_s = atan2(l2 * sin(knee_s), l1 + l2 * cos(knee_s));
    double beta_s = knee_s - alpha_s;
    c = (r_bent * r_bent - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    c = c > -1.0 ? c : -1.0;
    double knee_b = acos(c < 1.0 ? c : 1.0);
    double alpha_b = atan2(l2 * sin(knee_b), l1 + l2 * cos(knee_b));
    double beta_b = knee_b - alpha_b;
    double psi_low = atan(q_low), psi_high = atan(q_high);
    double h_lo = L[4], h_hi = L[5], k_lo = L[6], k_hi = L[7], a_lo = L[8], a_hi = L[9], m = ANGLE_MARGIN;
    return h_lo + m <= psi_low - alpha_b - p1 && psi_high - alpha_s - p0 <= h_hi - m &&
           (k_lo <= 0.0 || k_lo + m <= knee_s) && (k_hi >= PI || knee_b <= k_hi - m) &&
           a_lo + m <= -(psi_high + beta_b) && -(psi_low + beta_s) <= a_hi - m;
}

/* leg_bounds.LegBounds.box_bounds then bounds_of: the support leg standing on (fx, fz) under hips anywhere in
 * [hx0, hx1] x [hz0, hz1] [m] (libm's hypot: within an ulp of Python's, which _LENGTH_MARGIN covers). */
static int stance_surely(const double *L, double ankle, double hx0, double hx1, double hz0, double hz1, double fx,
                         double fz) {
    double x_lo = hx0 - fx, x_hi = hx1 - fx;
    double z_lo = hz0 - (fz + ankle), z_hi = hz1 - (fz + ankle);
    if (!(z_lo > 0.0 && x_lo <= x_hi && z_lo <= z_hi)) return 0;
    double near = (x_lo <= 0.0 && 0.0 <= x_hi) ? 0.0 : fmin(fabs(x_lo), fabs(x_hi));
    double r0 = hypot(near, z_lo), r1 = hypot(fmax(fabs(x_lo), fabs(x_hi)), z_hi);
    double q0 = x_lo / (x_lo < 0.0 ? z_lo : z_hi), q1 = x_hi / (x_hi < 0.0 ? z_hi : z_lo);
    return bounds_of(L, r0, r1, q0, q1, z_lo);
}

/* The reach and joint limits of the swing leg on the samples (swing_search.Reach.ok, the reference's test):
 * hypot(sx - hip x, sz + ankle - hip z) within [r_min, r_max] at every sample, and both legs within their joint
 * limits. YES or NO only where that holds for every hip within hip_err of this one (the distances at least
 * 2 hip_err + 1e-12 m inside the reach, or one as far outside: far more than numpy's hypot and this sqrt differ
 * by); YES for the joints only by the bounds (the swing leg's by its samples' distances and directions, widened
 * by the hip's error; the support leg's by the box of the hips, widened so); else ASK. The reach numbers R:
 * r_min, r_max, ankle. */
static int reaches(Search *s, const double *R, const double *sx, const double *sz) {
    if (!hip_at(s)) return ASK;
    double r_min = R[0], r_max = R[1], ankle = R[2];
    double e = s->hip_err, margin = 2.0 * e + 1e-12;
    double r_lo = INFINITY, r_hi = -INFINITY, q_lo = INFINITY, q_hi = -INFINITY, dz_hi = -INFINITY;
    double hx_lo = INFINITY, hx_hi = -INFINITY, hz_lo = INFINITY, hz_hi = -INFINITY;
    int surely = 1;
    for (int i = 0; i < SAMPLES; i++) {
        double dx = sx[i] - s->hx[i], dz = (sz[i] + ankle) - s->hz[i];
        double r = sqrt(dx * dx + dz * dz); /* within 2 ulp of numpy's hypot: far inside the margin */
        if (!isfinite(r)) return ASK;
        if (r < r_min - margin || r > r_max + margin) return NO; /* fails whatever the hip's last bits */
        if (!(r >= r_min + margin && r <= r_max - margin)) surely = 0;
        if (r < r_lo) r_lo = r;
        if (r > r_hi) r_hi = r;
        if (dz > dz_hi) dz_hi = dz;
        if (dz < 0.0) {
            double q = dx / dz;
            if (q < q_lo) q_lo = q;
            if (q > q_hi) q_hi = q;
        }
        if (s->hx[i] < hx_lo) hx_lo = s->hx[i];
        if (s->hx[i] > hx_hi) hx_hi = s->hx[i];
        if (s->hz[i] < hz_lo) hz_lo = s->hz[i];
        if (s->hz[i] > hz_hi) hz_hi = s->hz[i];
    }
    if (!surely || s->legs == NULL) return ASK;
    /* the swing leg: the hip above the ankle throughout, by more than the hip's error */
    double z_low = -dz_hi - 2.0 * e;
    if (!(z_low > 0.0)) return ASK;
    double wq = 2.0 * e * (1.0 + fmax(fabs(q_lo), fabs(q_hi))) / z_low + 1e-15;
    if (!bounds_of(s->legs, r_lo - margin, r_hi + margin, q_lo - wq, q_hi + wq, z_low)) return ASK;
    if (!stance_surely(s->legs, ankle, hx_lo - e, hx_hi + e, hz_lo - e, hz_hi + e, s->foot_x, s->foot_z))
        return ASK;
    return YES;
}

/* One candidate (x, z profiles): does it clear the ground within the leg's reach and joint limits? */
static int fits(Search *s, const double *R, const Prof *x, const Prof *z) {
    double sx[SAMPLES], sz[SAMPLES];
    positions(x, s->ts, sx);
    positions(z, s->ts, sz);
    if (!all_finite(sx, SAMPLES) || !all_finite(sz, SAMPLES)) return ASK;
    if (!clears(s, sx, sz)) return s->g->outside ? DECLINE : NO;
    return reaches(s, R, sx, sz);
}

/* ---- argument reading ---- */

/* The floats of a list or tuple into a fresh array (PyMem_Free it); NULL with an exception set. `*odd` (if
 * given) set when one is not finite, or (if `sorted`) one is less than the one before. */
static double *read_floats(PyObject *seq, Py_ssize_t *n, const char *what, int *odd, int sorted) {
    PyObject *fast = PySequence_Fast(seq, what);
    if (fast == NULL) return NULL;
    Py_ssize_t len = PySequence_Fast_GET_SIZE(fast);
    double *out = PyMem_Malloc(sizeof(double) * (size_t)(len > 0 ? len : 1));
    if (out == NULL) {
        Py_DECREF(fast);
        PyErr_NoMemory();
        return NULL;
    }
    PyObject **items = PySequence_Fast_ITEMS(fast);
    double before = -INFINITY, zeros = 0.0; /* zeros: the sum of v * 0, NaN if a v is inf or NaN */
    int bad = 0;
    for (Py_ssize_t k = 0; k < len; k++) {
        PyObject *o = items[k];
        double v;
        if (PyFloat_CheckExact(o)) v = PyFloat_AS_DOUBLE(o);
        else {
            v = PyFloat_AsDouble(o);
            if (v == -1.0 && PyErr_Occurred()) {
                Py_DECREF(fast);
                PyMem_Free(out);
                return NULL;
            }
        }
        zeros += v * 0.0;
        if (sorted) {
            bad |= v < before;
            before = v;
        }
        out[k] = v;
    }
    Py_DECREF(fast);
    *n = len;
    if (odd != NULL) *odd = bad | (zeros != 0.0);
    return out;
}

/* Floats from args[first:first + n] into out; 0 with an exception set. */
static int read_args(PyObject *const *args, Py_ssize_t first, Py_ssize_t n, double *out) {
    for (Py_ssize_t k = 0; k < n; k++) {
        PyObject *o = args[first + k];
        out[k] = PyFloat_CheckExact(o) ? PyFloat_AS_DOUBLE(o) : PyFloat_AsDouble(o);
        if (out[k] == -1.0 && PyErr_Occurred()) return 0;
    }
    return 1;
}

/* The planned hip's 15 numbers (see hip_at) from a tuple of floats into H; 0 with an exception set. */
static int read_hip(PyObject *o, double *H) {
    if (!PyTuple_Check(o) || PyTuple_GET_SIZE(o) != 15) {
        PyErr_SetString(PyExc_TypeError, "hip must be a tuple of 15 floats");
        return 0;
    }
    for (int k = 0; k < 15; k++) {
        PyObject *v = PyTuple_GET_ITEM(o, k);
        H[k] = PyFloat_CheckExact(v) ? PyFloat_AS_DOUBLE(v) : PyFloat_AsDouble(v);
        if (H[k] == -1.0 && PyErr_Occurred()) return 0;
    }
    return 1;
}

/* The joint-limit bounds' 13 numbers (see bounds_of), or None: into L; 0 with an exception set; *has 0 for None. */
static int read_legs(PyObject *o, double *L, int *has) {
    *has = 0;
    if (o == Py_None) return 1;
    if (!PyTuple_Check(o) || PyTuple_GET_SIZE(o) != 13) {
        PyErr_SetString(PyExc_TypeError, "legs must be None or a tuple of 13 floats");
        return 0;
    }
    for (int k = 0; k < 13; k++) {
        PyObject *v = PyTuple_GET_ITEM(o, k);
        L[k] = PyFloat_AsDouble(v);
        if (L[k] == -1.0 && PyErr_Occurred()) return 0;
    }
    *has = 1;
    return 1;
}

/* The ground from the two lists; 0 with an exception set, 1 ready, -1 not for the kernel (non-finite, unsorted). */
static int read_ground(PyObject *xs, PyObject *zs, double d, double lo, double hi, Ground *g, double **bx,
                       double **bz) {
    Py_ssize_t nx, nz;
    int odd_x, odd_z;
    *bx = read_floats(xs, &nx, "ground x must be a sequence of floats", &odd_x, 1);
    if (*bx == NULL) return 0;
    *bz = read_floats(zs, &nz, "ground z must be a sequence of floats", &odd_z, 0);
    if (*bz == NULL) return 0;
    if (nx != nz) {
        PyErr_SetString(PyExc_ValueError, "ground x and z differ in length");
        return 0;
    }
    g->x = *bx;
    g->z = *bz;
    g->n = nx;
    g->d = d;
    g->lo = lo;
    g->hi = hi;
    g->outside = 0;
    /* x sorted and finite, z finite */
    if (odd_x || odd_z || !(d >= 0.0) || !isfinite(d) || !(lo <= hi)) return -1;
    return 1;
}

static int search_init(Search *s, Ground *g, double t0, double t1, double above, double margin,
                       double foothold, const double *hip, const double *legs, double fx, double fz) {
    s->g = g;
    s->above = above;
    s->margin = margin;
    s->foothold = foothold;
    s->hip_done = 0;
    s->hip_args = hip;
    s->legs = legs;
    s->foot_x = fx;
    s->foot_z = fz;
    s->need = NULL;
    s->queue = NULL;
    if (!sample_times(t0, t1, s->ts)) return 0;
    if (!(margin >= -TOUCH)) return 0; /* what a point asks is then not monotone in its height */
    size_t n = (size_t)(g->n > 0 ? g->n : 1);
    s->need = PyMem_Malloc(sizeof(double) * n);
    s->queue = PyMem_Malloc(sizeof(Py_ssize_t) * n);
    if (s->need == NULL || s->queue == NULL) {
        PyErr_NoMemory();
        return 0;
    }
    return 1;
}

/* swing._first_half_x: x from rest at t_start to x_r at t_mid, arriving with speed _JUNCTION times the average,
 * then running on for _RUN_ON. */
static int first_half_x(double t_start, double t_mid, double x0, double x_r, Prof *x) {
    double v_r = JUNCTION * (x_r - x0) / py_max(t_mid - t_start, 1e-6);
    double a[3] = {x0, 0.0, 0.0}, b[3] = {x_r, v_r, 0.0}, c[3] = {x_r + v_r * RUN_ON, v_r, 0.0};
    x->n = 2;
    return between(t_start, t_mid, a, b, &x->p[0]) && between(t_mid, t_mid + RUN_ON, b, c, &x->p[1]);
}

/* The arguments both searches take: ground x, ground z (lists of floats: the sensed points with lo <= x <= hi),
 * hip (see hip_at), reach (r_min, r_max, ankle [m]), legs (see bounds_of, or None), first (the candidate to start
 * from), then the floats d, margin, clearance, foot x, foot z, lo, hi [m], then the search's own floats. */
typedef struct {
    Ground g;
    double *bx, *bz;
    double H[15], R[3], L[13], f[17];
    int has_legs;
    long first;
} Call;

#define COMMON 13

static int bind_types(void); /* (below, with the objects it builds) */

/* Reads a call's arguments (n_own floats of its own into c->f[7:], then a point); 0 with an exception set, 1
 * ready, -1 not for the kernel (a number not finite, the ground unsorted). Free c->bx and c->bz whatever it
 * returns. */
static int read_call(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t n_own, const char *name, Call *c) {
    c->bx = c->bz = NULL;
    if (nargs != COMMON + n_own + 1) { /* (the last: a point, see lift and land) */
        PyErr_Format(PyExc_TypeError, "%s takes %d arguments", name, (int)(COMMON + n_own + 1));
        return 0;
    }
    if (!bind_types()) return 0;
    if (!read_hip(args[2], c->H)) return 0;
    PyObject *reach = args[3];
    if (!PyTuple_Check(reach) || PyTuple_GET_SIZE(reach) != 3) {
        PyErr_SetString(PyExc_TypeError, "reach must be a tuple (r_min, r_max, ankle)");
        return 0;
    }
    for (int k = 0; k < 3; k++) {
        c->R[k] = PyFloat_AsDouble(PyTuple_GET_ITEM(reach, k));
        if (c->R[k] == -1.0 && PyErr_Occurred()) return 0;
    }
    if (!read_legs(args[4], c->L, &c->has_legs)) return 0;
    c->first = PyLong_AsLong(args[5]);
    if (c->first == -1 && PyErr_Occurred()) return 0;
    if (!read_args(args, 6, 7 + n_own, c->f)) return 0;
    int ok = read_ground(args[0], args[1], c->f[0], c->f[5], c->f[6], &c->g, &c->bx, &c->bz);
    if (ok <= 0) return ok;
    if (!all_finite(c->f, (int)(7 + n_own)) || !all_finite(c->R, 3) || (c->has_legs && !all_finite(c->L, 13)))
        return -1;
    return 1;
}

/* ---- the chosen path as Python objects ---- */

static PyObject *T_quintic, *T_profile, *T_path; /* quintic.Quintic, quintic.Profile, swing.SwingPath */
static PyObject *s_t0, *s_t1, *s_c, *s_size, *s_pieces, *s_start, *s_end, *s_apex, *s_x, *s_z, *no_args;

/* The classes, from their modules (loaded by then: swing_legs imports them before it calls a search). */
static int bind_types(void) {
    if (T_path != NULL) return 1;
    PyObject *quintic = PyImport_ImportModule("meltran_viz.quintic");
    PyObject *swing = quintic ? PyImport_ImportModule("meltran_viz.swing") : NULL;
    if (swing != NULL) {
        T_quintic = PyObject_GetAttrString(quintic, "Quintic");
        T_profile = T_quintic ? PyObject_GetAttrString(quintic, "Profile") : NULL;
        T_path = T_profile ? PyObject_GetAttrString(swing, "SwingPath") : NULL;
    }
    Py_XDECREF(quintic);
    Py_XDECREF(swing);
    if (T_path == NULL || !PyType_Check(T_quintic) || !PyType_Check(T_profile) || !PyType_Check(T_path)) {
        Py_CLEAR(T_quintic);
        Py_CLEAR(T_profile);
        Py_CLEAR(T_path);
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "Quintic, Profile, SwingPath must be classes");
        return 0;
    }
    return 1;
}

/* An instance of a frozen dataclass as its generated __init__ makes it: object.__new__(type), then
 * object.__setattr__ for each field in order (the values borrowed). The fields are fixed here:
 * tests/test_swing_compiled.py checks the classes still have just these, and no __post_init__. */
static PyObject *frozen(PyObject *type, int n, PyObject *const *names, PyObject *const *values) {
    PyObject *obj = PyBaseObject_Type.tp_new((PyTypeObject *)type, no_args, NULL);
    if (obj == NULL) return NULL;
    for (int k = 0; k < n; k++)
        if (PyObject_GenericSetAttr(obj, names[k], values[k]) < 0) {
            Py_DECREF(obj);
            return NULL;
        }
    return obj;
}

/* A Quintic of the piece's numbers: Quintic(t0, t1, c), its size cache -1 (not computed). */
static PyObject *quintic_object(const Piece *q) {
    PyObject *c = PyTuple_New(6), *t0 = PyFloat_FromDouble(q->t0), *t1 = PyFloat_FromDouble(q->t1);
    PyObject *size = PyFloat_FromDouble(-1.0), *out = NULL;
    int ok = c != NULL && t0 != NULL && t1 != NULL && size != NULL;
    for (int j = 0; ok && j < 6; j++) {
        PyObject *v = PyFloat_FromDouble(q->c[j]);
        ok = v != NULL;
        if (ok) PyTuple_SET_ITEM(c, j, v);
    }
    if (ok) {
        PyObject *names[4] = {s_t0, s_t1, s_c, s_size}, *values[4] = {t0, t1, c, size};
        out = frozen(T_quintic, 4, names, values);
    }
    Py_XDECREF(c);
    Py_XDECREF(t0);
    Py_XDECREF(t1);
    Py_XDECREF(size);
    return out;
}

/* A Profile of the profile's pieces. */
static PyObject *profile_object(const Prof *f) {
    PyObject *pieces = PyTuple_New(f->n);
    if (pieces == NULL) return NULL;
    for (int k = 0; k < f->n; k++) {
        PyObject *q = quintic_object(&f->p[k]);
        if (q == NULL) {
            Py_DECREF(pieces);
            return NULL;
        }
        PyTuple_SET_ITEM(pieces, k, q);
    }
    PyObject *out = frozen(T_profile, 1, &s_pieces, &pieces);
    Py_DECREF(pieces);
    return out;
}

/* SwingPath(start, end, t0, t1, apex, x, z) of the candidate; start and end (points) as the caller gives them. */
static PyObject *path_object(PyObject *start, PyObject *end, double t0, double t1, double apex, const Prof *x,
                             const Prof *z) {
    PyObject *v[7] = {start, end, PyFloat_FromDouble(t0), PyFloat_FromDouble(t1), PyFloat_FromDouble(apex),
                      profile_object(x), profile_object(z)};
    PyObject *out = NULL;
    if (v[2] && v[3] && v[4] && v[5] && v[6]) {
        PyObject *names[7] = {s_start, s_end, s_t0, s_t1, s_apex, s_x, s_z};
        out = frozen(T_path, 7, names, v);
    } else if (!PyErr_Occurred())
        PyErr_NoMemory();
    for (int k = 2; k < 7; k++) Py_XDECREF(v[k]);
    return out;
}

/* The result tuple (status, candidate index, apex [m], grounded, the candidate's SwingPath: what lift_path or
 * land_path returns when they choose it, bit for bit; None when the candidate could not be built here). */
static PyObject *answer(int status, int k, double apex, int grounded, PyObject *path) {
    if (path == NULL && PyErr_Occurred()) return NULL;
    return Py_BuildValue("(iidON)", status, k, apex, grounded ? Py_True : Py_False, path ? path : Py_NewRef(Py_None));
}

/* swing_legs.SwingLegs._lift's two searches (swing.lift_path: strict, over the ground on to where the next
 * foothold may be, `far`; then not strict, over the ground to the new foothold x_r): the first candidate from
 * `first` on of their 40 (20 a search, rise-major as lift_path tries them) that fits, FITS; or one the kernel
 * cannot decide, UNDECIDED (the Python decides it, and calls again from the next if it does not fit); or
 * NONE_FITS (the last candidate: the most cautious timing, what lift_path returns when not strict); with the
 * apex [m] of its search. None: the kernel cannot take this call (the Python search runs).
 * lift(ground x, ground z, hip, reach, legs, first, d, margin, clearance, foot x, foot z, lo, hi,
 *      t0, t_mid, x0, z0, x_r, far, floor, start) -> (status, k, apex, False, path) or None; start: the lift-off
 *      point (x0, z0) as the path is to hold it */
static PyObject *lift(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Call c;
    Search s;
    s.need = NULL;
    s.queue = NULL;
    PyObject *result = NULL;
    int ok = read_call(args, nargs, 7, "lift", &c);
    if (ok == 0) goto done;
    double margin = c.f[1], clearance = c.f[2];
    double t0 = c.f[7], t_mid = c.f[8], x0 = c.f[9], z0 = c.f[10], x_r = c.f[11], far = c.f[12], floor_ = c.f[13];
    if (ok < 0 || c.first < 0 || c.first >= 40 ||
        !search_init(&s, &c.g, t0, t_mid, z0 + OBSTACLE, margin, x0, c.H, c.has_legs ? c.L : NULL, c.f[3],
                     c.f[4])) {
        if (!PyErr_Occurred()) result = Py_NewRef(Py_None);
        goto done;
    }
    double span = py_max(t_mid - t0, 1e-6);
    for (int pass = (int)(c.first / 20); pass < 2; pass++) {
        double b = pass == 0 ? far : x_r;
        double top = py_max(ground_top(&c.g, py_min(x0, b) - c.g.d, py_max(x0, b) + c.g.d), floor_);
        double apex = top + py_max(clearance, margin);
        if (!isfinite(apex) || c.g.outside) {
            result = Py_NewRef(Py_None);
            goto done;
        }
        for (int k = pass == c.first / 20 ? (int)(c.first % 20) : 0; k < 20; k++) {
            double rise = RISES[k / 5], lead = LEADS[k % 5];
            double za[3] = {z0, 0.0, 0.0}, zb[3] = {apex, 0.0, 0.0};
            Prof x, z;
            z.n = 1;
            int built = between(t0, t0 + rise * span, za, zb, &z.p[0]) &&
                        first_half_x(t0 + lead * rise * span, t_mid, x0, x_r, &x);
            int verdict = built ? fits(&s, c.R, &x, &z) : ASK;
            if (verdict == DECLINE) {
                result = Py_NewRef(Py_None);
                goto done;
            }
            if (verdict == YES || verdict == ASK || (pass == 1 && k == 19)) {
                int status = verdict == YES ? FITS : verdict == ASK ? UNDECIDED : NONE_FITS;
                PyObject *path = NULL, *end = built ? Py_BuildValue("(dd)", x_r, apex) : NULL;
                if (end != NULL) path = path_object(args[20], end, t0, t_mid, apex, &x, &z);
                Py_XDECREF(end);
                result = answer(status, pass * 20 + k, apex, 0, path);
                goto done;
            }
        }
    }
done:
    PyMem_Free(s.need);
    PyMem_Free(s.queue);
    PyMem_Free(c.bx);
    PyMem_Free(c.bz);
    return result;
}

/* swing_legs.SwingLegs._land's search (swing.land_path): from the sole's state (x0, vx0, ax0), (z0, vz0, az0)
 * at t0 to rest on (x1, z1) at t1 (the top of the ground to cross as _land takes it: the highest point within d
 * of the sole's way from x0 to x1, or z1 if higher), the first candidate from `first` on (fall-major as land_path
 * tries them: 5 falls x 5 overlaps, or 3 x 5 from a sole at rest on its tread) that fits, FITS; UNDECIDED; or
 * NONE_FITS (the last); with the apex [m] and whether the sole starts grounded (which falls). None: not for the
 * kernel.
 * land(ground x, ground z, hip, reach, legs, first, d, margin, clearance, foot x, foot z, lo, hi,
 *      t0, t1, x0, vx0, ax0, z0, vz0, az0, x1, z1, end) -> (status, k, apex, grounded, path) or None; end: the
 *      foothold (x1, z1) as the path is to hold it */
static PyObject *land(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    Call c;
    Search s;
    s.need = NULL;
    s.queue = NULL;
    PyObject *result = NULL;
    int ok = read_call(args, nargs, 10, "land", &c);
    if (ok == 0) goto done;
    double margin = c.f[1], clearance = c.f[2];
    double t0 = c.f[7], t1 = c.f[8], x0 = c.f[9], vx0 = c.f[10], ax0 = c.f[11], z0 = c.f[12], vz0 = c.f[13];
    double az0 = c.f[14], x1 = c.f[15], z1 = c.f[16];
    if (ok < 0) {
        result = Py_NewRef(Py_None);
        goto done;
    }
    double top = py_max(ground_top(&c.g, py_min(x0, x1) - c.g.d, py_max(x0, x1) + c.g.d), z1);
    /* land_path's numbers, its operations in its order */
    int moving = x1 != x0 || vx0 != 0.0;
    double apex = moving ? py_max(z0, top + py_max(clearance, margin)) : py_max(z0, z1);
    int grounded = vx0 == 0.0 && fabs(z0 - ground_top(&c.g, x0 - c.g.d, x0 + c.g.d)) < OBSTACLE;
    double above = (grounded ? py_max(z0, z1) : z1) + OBSTACLE;
    double span = py_max(t1 - t0, 1e-6);
    int n_falls = grounded ? 3 : 5;
    const double *falls = grounded ? FALLS_GROUNDED : FALLS;
    if (c.first < 0 || c.first >= 5 * n_falls || !isfinite(apex) || c.g.outside ||
        !search_init(&s, &c.g, t0, t1, above, margin, x1, c.H, c.has_legs ? c.L : NULL, c.f[3], c.f[4])) {
        if (!PyErr_Occurred()) result = Py_NewRef(Py_None);
        goto done;
    }
    for (int k = (int)c.first; k < 5 * n_falls; k++) {
        double fall = falls[k / 5], overlap = OVERLAPS[k % 5];
        double t_fall = t1 - fall * span;
        double ha[3] = {z0, vz0, az0}, hb[3] = {apex, 0.0, 0.0};
        double ra[3] = {t_fall > t0 ? apex : z0, t_fall <= t0 ? vz0 : 0.0, t_fall <= t0 ? az0 : 0.0};
        double rb[3] = {z1, 0.0, 0.0};
        double xa[3] = {x0, vx0, ax0}, xb[3] = {x1, 0.0, 0.0};
        Prof x, z;
        z.n = 2;
        x.n = 1;
        double t_x = t_fall + overlap * fall * span;
        int built = between(t0, t_fall, ha, hb, &z.p[0]) && between(t_fall, t1, ra, rb, &z.p[1]) &&
                    between(t0, t_x, xa, xb, &x.p[0]);
        int verdict = built ? fits(&s, c.R, &x, &z) : ASK;
        if (verdict == DECLINE) {
            result = Py_NewRef(Py_None);
            goto done;
        }
        if (verdict == YES || verdict == ASK || k == 5 * n_falls - 1) {
            int status = verdict == YES ? FITS : verdict == ASK ? UNDECIDED : NONE_FITS;
            PyObject *path = NULL, *begin = built ? Py_BuildValue("(dd)", x0, z0) : NULL;
            if (begin != NULL) path = path_object(begin, args[23], t0, t1, apex, &x, &z);
            Py_XDECREF(begin);
            result = answer(status, k, apex, grounded, path);
            goto done;
        }
    }
done:
    PyMem_Free(s.need);
    PyMem_Free(s.queue);
    PyMem_Free(c.bx);
    PyMem_Free(c.bz);
    return result;
}

/* Quintic.between for the tests: (t0, t1, (c0, ..., c5)), or None where the kernel hands the candidate back. */
static PyObject *quintic(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double v[8];
    if (nargs != 8) {
        PyErr_SetString(PyExc_TypeError, "quintic(t0, t1, p0, v0, a0, p1, v1, a1) takes 8 floats");
        return NULL;
    }
    if (!read_args(args, 0, 8, v)) return NULL;
    Piece q;
    if (!between(v[0], v[1], v + 2, v + 5, &q)) Py_RETURN_NONE;
    return Py_BuildValue("(dd(dddddd))", q.t0, q.t1, q.c[0], q.c[1], q.c[2], q.c[3], q.c[4], q.c[5]);
}

/* ---- the pieces of a path (quintic.Quintic objects) ---- */

/* A Quintic's (t0, t1, c) into q; 0 with an exception set. */
static int read_piece(PyObject *o, Piece *q) {
    PyObject *t0 = PyObject_GetAttr(o, s_t0), *t1 = t0 ? PyObject_GetAttr(o, s_t1) : NULL;
    PyObject *c = t1 ? PyObject_GetAttr(o, s_c) : NULL;
    int ok = c != NULL;
    if (ok) {
        q->t0 = PyFloat_AsDouble(t0);
        q->t1 = PyFloat_AsDouble(t1);
        ok = !PyErr_Occurred();
    }
    if (ok && (!PyTuple_Check(c) || PyTuple_GET_SIZE(c) != 6)) {
        PyErr_SetString(PyExc_TypeError, "a piece's c must be a tuple of 6 floats");
        ok = 0;
    }
    for (int k = 0; ok && k < 6; k++) {
        q->c[k] = PyFloat_AsDouble(PyTuple_GET_ITEM(c, k));
        ok = !(q->c[k] == -1.0 && PyErr_Occurred());
    }
    Py_XDECREF(t0);
    Py_XDECREF(t1);
    Py_XDECREF(c);
    return ok;
}

/* quintic.Profile.value: (p, v, a) at one time t of the pieces (a tuple of Quintic), as Python floats compute
 * it (Quintic.value: t clamped into the piece by Python's max and min, p by Horner's steps, v and a by theirs;
 * before the first piece and after the last the value holds, v = a = 0). NULL with an exception set. */
static PyObject *profile_value(PyObject *seq, double t) {
    PyObject *pieces = PySequence_Fast(seq, "pieces must be a sequence of Quintic");
    if (pieces == NULL) return NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(pieces);
    PyObject **items = PySequence_Fast_ITEMS(pieces);
    Piece first, last, q;
    int ok = n > 0 && read_piece(items[0], &first) && read_piece(items[n - 1], &last);
    int hold = ok && (t < first.t0 || t > last.t1);
    if (hold) q = t < first.t0 ? first : last;
    else if (ok) {
        q = first;
        for (Py_ssize_t k = 1; ok && k < n; k++) {
            Piece r;
            ok = read_piece(items[k], &r);
            if (ok && r.t0 <= t) q = r;
        }
    }
    Py_DECREF(pieces);
    if (!ok) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_IndexError, "a profile of no pieces");
        return NULL;
    }
    double m = q.t0 > t ? q.t0 : t;
    m = q.t1 < m ? q.t1 : m;
    double tau = m - q.t0;
    const double *c = q.c;
    double p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
    if (hold) return Py_BuildValue("(ddd)", p, 0.0, 0.0);
    double v = c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
    double a = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
    return Py_BuildValue("(ddd)", p, v, a);
}

/* swing.SwingPath.state: state(x pieces, z pieces, t) -> ((x, vx, ax), (z, vz, az)), Profile.value of both. */
static PyObject *state(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double t;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "state(x pieces, z pieces, t)");
        return NULL;
    }
    if (!read_args(args, 2, 1, &t)) return NULL;
    PyObject *x = profile_value(args[0], t);
    if (x == NULL) return NULL;
    PyObject *z = profile_value(args[1], t);
    if (z == NULL) {
        Py_DECREF(x);
        return NULL;
    }
    return Py_BuildValue("(NN)", x, z);
}

/* Ground.clears for the tests: clears(ground x, ground z, d, above, margin, foothold, sole x, sole z) with 60 sole
 * samples, True or False; None where the kernel would hand the candidate back (a number not finite, x unsorted). */
static PyObject *clears_(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double v[4];
    if (nargs != 8) {
        PyErr_SetString(PyExc_TypeError, "clears(x, z, d, above, margin, foothold, sole x, sole z)");
        return NULL;
    }
    if (!read_args(args, 2, 4, v)) return NULL;
    Ground g;
    double *bx = NULL, *bz = NULL, *sx = NULL, *sz = NULL;
    Py_ssize_t nsx = 0, nsz = 0;
    PyObject *result = NULL;
    Search s;
    s.need = NULL;
    s.queue = NULL;
    int ok = read_ground(args[0], args[1], v[0], -INFINITY, INFINITY, &g, &bx, &bz);
    if (ok == 0) goto done;
    sx = read_floats(args[6], &nsx, "sole x must be a sequence of floats", NULL, 0);
    if (sx == NULL) goto done;
    sz = read_floats(args[7], &nsz, "sole z must be a sequence of floats", NULL, 0);
    if (sz == NULL) goto done;
    if (nsx != SAMPLES || nsz != SAMPLES) {
        PyErr_SetString(PyExc_ValueError, "60 sole samples");
        goto done;
    }
    if (ok < 0 || !all_finite(v, 4) || !all_finite(sx, SAMPLES) || !all_finite(sz, SAMPLES) ||
        !search_init(&s, &g, 0.0, 1.0, v[1], v[2], v[3], NULL, NULL, 0.0, 0.0)) {
        if (!PyErr_Occurred()) result = Py_NewRef(Py_None);
        goto done;
    }
    result = PyBool_FromLong(clears(&s, sx, sz));
done:
    PyMem_Free(s.need);
    PyMem_Free(s.queue);
    PyMem_Free(bx);
    PyMem_Free(bz);
    PyMem_Free(sx);
    PyMem_Free(sz);
    return result;
}

/* The hip at the 60 sample times of [t0, t1] for the tests: ([x], [z], hip_err), or None (not computable). */
static PyObject *hip(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double t[2], H[15];
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "hip(numbers: a tuple of 15 floats, t0, t1)");
        return NULL;
    }
    if (!read_hip(args[0], H) || !read_args(args, 1, 2, t)) return NULL;
    Search s;
    s.hip_done = 0;
    s.hip_args = H;
    if (!sample_times(t[0], t[1], s.ts) || !hip_at(&s)) Py_RETURN_NONE;
    PyObject *xs = PyList_New(SAMPLES), *zs = PyList_New(SAMPLES);
    if (xs == NULL || zs == NULL) {
        Py_XDECREF(xs);
        Py_XDECREF(zs);
        return NULL;
    }
    for (int i = 0; i < SAMPLES; i++) {
        PyList_SET_ITEM(xs, i, PyFloat_FromDouble(s.hx[i]));
        PyList_SET_ITEM(zs, i, PyFloat_FromDouble(s.hz[i]));
    }
    return Py_BuildValue("(NNd)", xs, zs, s.hip_err);
}

static PyMethodDef methods[] = {
    {"lift", (PyCFunction)(void (*)(void))lift, METH_FASTCALL, "SwingLegs._lift's searches (see the source)"},
    {"land", (PyCFunction)(void (*)(void))land, METH_FASTCALL, "SwingLegs._land's search (see the source)"},
    {"quintic", (PyCFunction)(void (*)(void))quintic, METH_FASTCALL, "Quintic.between's numbers, for the tests"},
    {"hip", (PyCFunction)(void (*)(void))hip, METH_FASTCALL, "the planned hip at the samples, for the tests"},
    {"clears", (PyCFunction)(void (*)(void))clears_, METH_FASTCALL, "Ground.clears on 60 samples, for the tests"},
    {"state", (PyCFunction)(void (*)(void))state, METH_FASTCALL, "SwingPath.state: Profile.value of x and z"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_c_swing", "The swing searches of §4(c).", -1, methods};

PyMODINIT_FUNC PyInit__c_swing(void) {
    PyObject **names[10] = {&s_t0, &s_t1, &s_c, &s_size, &s_pieces, &s_start, &s_end, &s_apex, &s_x, &s_z};
    const char *texts[10] = {"t0", "t1", "c", "size", "pieces", "start", "end", "apex", "x", "z"};
    for (int k = 0; k < 10; k++)
        if ((*names[k] = PyUnicode_InternFromString(texts[k])) == NULL) return NULL;
    if ((no_args = PyTuple_New(0)) == NULL) return NULL;
    return PyModule_Create(&module);
}
