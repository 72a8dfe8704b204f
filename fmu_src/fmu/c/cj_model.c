/* Physics of the joint FMU: torque laws, gravity, forcing, RK4. See cj_model.h. */
#include "cj_model.h"
#include "cj_interface.h"

#include <math.h>
#include <stdio.h>

#define CJ_PI 3.14159265358979323846

/* Cable length l(theta) of model.md 2.2 (fmu_src/model/torque.py CableGeometry.length) and its
 * slope J1 = dl/dtheta, by forward-mode differentiation written out (each quantity q with its
 * derivative dq): exact to rounding like a complex step, in plain C89 arithmetic (no complex
 * numbers, which MSVC and strict compilers lack). The value part keeps the operation order of
 * the Python code, so the two FMUs agree to rounding. */
static double cable_length_slope(const cj_params *p, double th, double *slope) {
    const double l1 = p->l1, l3 = p->l3, a = p->pulley_offset;
    double s = sin(th), c = cos(th);
    double l2sq = l1 * l1 + l3 * l3 - 2.0 * l1 * l3 * c, dl2sq = 2.0 * l1 * l3 * s;
    double db = sqrt(l2sq - a * l1 * s), ddb = (dl2sq - a * l1 * c) / (2.0 * db);
    double eg = sqrt(l2sq + a * l1 * s), deg = (dl2sq + a * l1 * c) / (2.0 * eg);
    double l_minus = sqrt(4.0 * l2sq - 4.0 * a * l1 * s + a * a);
    double dl_minus = (4.0 * dl2sq - 4.0 * a * l1 * c) / (2.0 * l_minus);
    double l_plus = sqrt(4.0 * l2sq + 4.0 * a * l1 * s + a * a);
    double dl_plus = (4.0 * dl2sq + 4.0 * a * l1 * c) / (2.0 * l_plus);
    double u1 = (a - 2.0 * l1 * s) / l_minus, du1 = (-2.0 * l1 * c - u1 * dl_minus) / l_minus;
    double u2 = a / l_minus, du2 = -u2 * dl_minus / l_minus;
    double v1 = (a + 2.0 * l1 * s) / l_plus, dv1 = (2.0 * l1 * c - v1 * dl_plus) / l_plus;
    double v2 = a / l_plus, dv2 = -v2 * dl_plus / l_plus;
    double beta = acos(u1) - acos(u2) + CJ_PI / 2;
    double gamma = acos(v1) - acos(v2) + CJ_PI / 2;
    /* d acos(u) = -du / sqrt(1 - u^2) */
    double dbeta = -du1 / sqrt(1.0 - u1 * u1) + du2 / sqrt(1.0 - u2 * u2);
    double dgamma = -dv1 / sqrt(1.0 - v1 * v1) + dv2 / sqrt(1.0 - v2 * v2);
    if (slope != NULL) *slope = a * (dbeta + dgamma) / 2.0 + ddb + deg;
    return a * (beta + gamma) / 2.0 + db + eg;
}

static double cable_length(const cj_params *p, double th) { return cable_length_slope(p, th, NULL); }

/* static inline (and the helpers below): gcc -O2 then inlines them into the RK4 stages; as calls they
 * were a third of the step (103 -> 68 ns per step, standalone, polynomial law). */
static inline double joint_torque_law(const cj_params *p, double d) {
    if (p->torque_law == CJ_LAW_CABLE) {
        double j1;
        double dl = cable_length_slope(p, d, &j1) - p->length_at_zero;
        return (p->cable_N * p->cable_N * p->cable_k * dl + p->cable_N * p->cable_F0) * j1;
    }
    return p->poly_a * d + p->poly_y * (d * d * d);
}

double cj_joint_torque_law(const cj_params *p, double d) { return joint_torque_law(p, d); }

static inline double gravity_torque(const cj_params *p, double th) {
    switch (p->gravity_mode) {
    case CJ_GRAVITY_EXACT: return p->mgl * sin(th);
    case CJ_GRAVITY_TAYLOR: return p->mgl * (th - (th * th * th) / 6.0);
    default: return 0.0;
    }
}

static inline void plate(const cj_params *p, const cj_inputs *u, double t, double *thb, double *omb) {
    if (p->base_amplitude == 0.0) {
        /* No base motion (the usual case): skip the sin and cos, two of the three libm calls of each RK4
         * stage (C cannot drop them itself, they may set errno). The same values up to the sign of a zero. */
        *thb = u->angle;
        *omb = u->velocity;
        return;
    }
    *thb = u->angle + p->base_amplitude * sin(p->base_frequency * t);
    *omb = u->velocity + p->base_amplitude * p->base_frequency * cos(p->base_frequency * t);
}

static double forcing_at(const cj_params *p, double t) {
    if (p->forcing_amplitude == 0.0) return 0.0; /* unforced (the default): no cos; equal up to a zero's sign */
    return p->forcing_amplitude * cos(p->forcing_frequency * t + p->forcing_phase);
}

/* cj_rhs with the forcing torque at t given: RK4's stages 2 and 3 share their time, and C may not merge
 * the two cos calls itself (cos may set errno). */
static inline void rhs_forced(const cj_params *p, const cj_inputs *u, double t, const double y[2], double forcing,
                              double dy[2]) {
    double thb, omb;
    plate(p, u, t, &thb, &omb);
    dy[0] = y[1];
    dy[1] = (u->torque + forcing - p->damping * (y[1] - omb) - joint_torque_law(p, y[0] - thb)
             - gravity_torque(p, y[0])) / p->inertia;
}

void cj_rhs(const cj_params *p, const cj_inputs *u, double t, const double y[2], double dy[2]) {
    rhs_forced(p, u, t, y, forcing_at(p, t), dy);
}

static void rk4_step(const cj_params *p, const cj_inputs *u, double t, double y[2], double h) {
    double k1[2], k2[2], k3[2], k4[2], s[2];
    double f_half = forcing_at(p, t + 0.5 * h);
    int i;
    cj_rhs(p, u, t, y, k1);
    for (i = 0; i < 2; i++) s[i] = y[i] + (0.5 * h) * k1[i];
    rhs_forced(p, u, t + 0.5 * h, s, f_half, k2);
    for (i = 0; i < 2; i++) s[i] = y[i] + (0.5 * h) * k2[i];
    rhs_forced(p, u, t + 0.5 * h, s, f_half, k3);
    for (i = 0; i < 2; i++) s[i] = y[i] + h * k3[i];
    cj_rhs(p, u, t + h, s, k4);
    for (i = 0; i < 2; i++) y[i] = y[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

double cj_rk4_step_count(const cj_params *p, double span) {
    double n = ceil(span / p->internal_step - 1e-12);
    return n < 1 ? 1 : n;
}

void cj_advance(const cj_params *p, const cj_inputs *u, double t0, double y[2], double t1) {
    double span = t1 - t0;
    if (span <= 0) return;
    double n = cj_rk4_step_count(p, span);
    double h = span / n;
    double i;
    for (i = 0; i < n; i += 1.0) rk4_step(p, u, t0 + i * h, y, h);
}

void cj_compute_outputs(const cj_params *p, const cj_inputs *u, double t, const double y[2], cj_outputs *out) {
    double thb, omb, dy[2];
    plate(p, u, t, &thb, &omb);
    cj_rhs(p, u, t, y, dy);
    out->theta = y[0];
    out->omega = y[1];
    out->alpha = dy[1];
    out->joint_torque = cj_joint_torque_law(p, y[0] - thb) + p->damping * (y[1] - omb);
    out->input_power = out->joint_torque * omb;
}

/* Every parameter against the bounds of the interface table (the model description's min/max,
 * cj_interface.h), finite; a refusal names the FMU variable, its accepted range and unit. */
static int check_parameters(const double *r, const int *iv, char *msg, size_t msg_size) {
    int vr;
    for (vr = 0; vr < CJ_N_VARS; vr++) {
        double v, lo = cj_bound_min[vr], hi = cj_bound_max[vr];
        int open = cj_bound_open[vr];
        const char *unit = cj_var_unit[vr];
        if (cj_var_causality[vr] != CJ_PARAMETER) continue;
        v = cj_var_type[vr] == CJ_REAL ? r[vr] : (double)iv[vr];
        if (!isfinite(v)) {
            snprintf(msg, msg_size, "%s must be a finite number, got %.17g", cj_var_name[vr], v);
            return 0;
        }
        if (v < lo || v > hi || ((open & 1) && v == lo) || ((open & 2) && v == hi)) {
            snprintf(msg, msg_size, "%s must be %s%s%s, got %.17g", cj_var_name[vr], cj_bound_text[vr],
                     unit[0] ? " " : "", unit, v);
            return 0;
        }
    }
    return 1;
}

int cj_params_from_values(cj_params *p, const double *r, const int *iv, char *msg, size_t msg_size) {
    int mode = iv[CJ_VR_GRAVITY_MODE], law = iv[CJ_VR_TORQUE_LAW];
    if (!check_parameters(r, iv, msg, msg_size)) return 0;
    p->inertia = r[CJ_VR_INERTIA];
    p->damping = r[CJ_VR_DAMPING];
    p->gravity_mode = mode;
    p->mgl = mode == CJ_GRAVITY_OFF ? 0.0 : r[CJ_VR_MASS] * r[CJ_VR_G] * r[CJ_VR_LENGTH];
    p->torque_law = law;
    p->poly_a = r[CJ_VR_POLY_A];
    p->poly_y = r[CJ_VR_POLY_Y];
    p->cable_N = (double)iv[CJ_VR_CABLE_N];
    p->cable_k = r[CJ_VR_CABLE_K];
    p->cable_F0 = r[CJ_VR_CABLE_F0];
    p->l3 = r[CJ_VR_CABLE_L3];
    p->l1 = r[CJ_VR_CABLE_LAMBDA] * r[CJ_VR_CABLE_L3];
    p->pulley_offset = 4.0 * r[CJ_VR_CABLE_LAMBDA1] * r[CJ_VR_CABLE_L3];
    p->length_at_zero = law == CJ_LAW_CABLE ? cable_length(p, 0.0) : 0.0;
    p->forcing_amplitude = r[CJ_VR_FORCING_AMPLITUDE];
    p->forcing_frequency = r[CJ_VR_FORCING_FREQUENCY];
    p->forcing_phase = r[CJ_VR_FORCING_PHASE];
    p->base_amplitude = r[CJ_VR_BASE_AMPLITUDE];
    p->base_frequency = r[CJ_VR_BASE_FREQUENCY];
    p->internal_step = r[CJ_VR_INTERNAL_STEP];
    return 1;
}
