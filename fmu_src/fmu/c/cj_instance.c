/* The joint-FMU instance behind both FMI wrappers: see cj_instance.h.
 *
 * Values of parameters and inputs live in arrays indexed by value reference; outputs are
 * computed on demand from the state (in initialization mode: from the start values) and the
 * current inputs, so they always reflect the last set (feedthrough). Parameters are checked
 * at the end of initialization mode; a refusal is logged with its reason and returns Error.
 * With -DCJ_EMPTY_STEP a co-simulation step only advances time (a benchmark baseline).
 */
#include "cj_instance.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CJ_STATE_MAGIC 0x434a5354u /* "CJST" */
typedef struct {
    unsigned int magic;
    unsigned int size;
    cj_core core;
} cj_serialized;

static const char *const category_of_status[] = {"logInfo", "logStatusWarning", "logStatusWarning",
                                                 "logStatusError", "logStatusError"};

void cj_log(const cj_instance *c, cj_status status, const char *fmt, ...) {
    char buf[512];
    va_list ap;
    int on;
    if (c == NULL || c->emit == NULL || c->host_logger == NULL) return;
    on = status >= CJ_ERROR ? c->log_error : status >= CJ_WARNING ? c->log_warning : c->log_info;
    if (!on) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->emit(c, status, category_of_status[status], buf);
}

#define CJ_FAIL(c, ...) (cj_log((c), CJ_ERROR, __VA_ARGS__), CJ_ERROR)

static void reset_core(cj_core *core) {
    memset(core, 0, sizeof *core);
    memcpy(core->real, cj_real_start, sizeof core->real);
    memcpy(core->integer, cj_integer_start, sizeof core->integer);
    core->phase = CJ_PHASE_INSTANTIATED;
    core->y[0] = core->real[CJ_VR_INITIAL_ANGLE];
    core->y[1] = core->real[CJ_VR_INITIAL_VELOCITY];
}

static cj_inputs current_inputs(const cj_core *core) {
    cj_inputs u;
    u.torque = core->real[CJ_VR_EXTERNAL_TORQUE];
    u.angle = core->real[CJ_VR_INPUT_ANGLE];
    u.velocity = core->real[CJ_VR_INPUT_VELOCITY];
    return u;
}

cj_instance *cj_instantiate(const char *name, const char *token, int model_exchange, int fmi3, cj_emit emit,
                            cj_function host_logger, void *host_environment, int logging_on) {
    cj_instance tmp, *c;
    memset(&tmp, 0, sizeof tmp);
    tmp.name = (char *)(name ? name : CJ_MODEL_IDENTIFIER);
    tmp.emit = emit;
    tmp.host_logger = host_logger;
    tmp.host_environment = host_environment;
    tmp.log_error = tmp.log_warning = 1;
    if (token == NULL || strcmp(token, CJ_GUID) != 0) {
        cj_log(&tmp, CJ_ERROR, "GUID / instantiation token %s does not match this binary's %s",
               token ? token : "(null)", CJ_GUID);
        return NULL;
    }
    c = (cj_instance *)calloc(1, sizeof *c);
    if (c == NULL) return NULL;
    *c = tmp;
    c->model_exchange = model_exchange;
    c->fmi3 = fmi3;
    c->log_info = logging_on ? 1 : 0;
    c->name = (char *)malloc(strlen(tmp.name) + 1);
    if (c->name == NULL) { free(c); return NULL; }
    strcpy(c->name, tmp.name);
    reset_core(&c->core);
    return c;
}

void cj_free(cj_instance *c) {
    if (c == NULL) return;
    free(c->name);
    free(c);
}

cj_status cj_set_debug_logging(cj_instance *c, int on, size_t n, const char *const categories[]) {
    size_t i;
    if (n == 0) {
        c->log_error = c->log_warning = c->log_info = on;
        return CJ_OK;
    }
    for (i = 0; i < n; i++) { /* check all first: an unknown category changes nothing */
        const char *cat = categories ? categories[i] : NULL;
        if (cat == NULL || (strcmp(cat, "logStatusError") != 0 && strcmp(cat, "logStatusWarning") != 0
                            && strcmp(cat, "logInfo") != 0 && strcmp(cat, "logAll") != 0))
            return CJ_FAIL(c, "unknown log category \"%s\": this FMU has logStatusError, logStatusWarning, logInfo "
                              "and logAll", cat ? cat : "(null)");
    }
    for (i = 0; i < n; i++) {
        if (strcmp(categories[i], "logStatusError") == 0) c->log_error = on;
        else if (strcmp(categories[i], "logStatusWarning") == 0) c->log_warning = on;
        else if (strcmp(categories[i], "logInfo") == 0) c->log_info = on;
        else c->log_error = c->log_warning = c->log_info = on;
    }
    return CJ_OK;
}

/* ---- life cycle ------------------------------------------------------------------- */
cj_status cj_setup_experiment(cj_instance *c, double start, int stop_defined, double stop) {
    if (c->core.phase != CJ_PHASE_INSTANTIATED)
        return CJ_FAIL(c, "the experiment can be set up only after instantiation (or a reset)");
    if (!isfinite(start)) return CJ_FAIL(c, "the start time must be finite, got %g", start);
    if (stop_defined && !(stop >= start)) return CJ_FAIL(c, "the stop time %.17g s is before the start time %.17g s",
                                                          stop, start);
    c->core.time = start;
    c->core.stop_defined = stop_defined ? 1 : 0;
    c->core.stop_time = stop;
    return CJ_OK;
}

cj_status cj_enter_initialization(cj_instance *c) {
    if (c->core.phase != CJ_PHASE_INSTANTIATED)
        return CJ_FAIL(c, "initialization mode can be entered only once after instantiation (or a reset)");
    c->core.phase = CJ_PHASE_INITIALIZATION;
    return CJ_OK;
}

static const char *gravity_name(int mode) {
    return mode == CJ_GRAVITY_OFF ? "off" : mode == CJ_GRAVITY_EXACT ? "exact" : "taylor";
}

cj_status cj_exit_initialization(cj_instance *c) {
    char msg[256];
    if (c->core.phase != CJ_PHASE_INITIALIZATION) return CJ_FAIL(c, "not in initialization mode");
    if (!cj_params_from_values(&c->core.params, c->core.real, c->core.integer, msg, sizeof msg)) {
        c->core.phase = CJ_PHASE_ERROR;
        return CJ_FAIL(c, "invalid parameter: %s", msg);
    }
    c->core.y[0] = c->core.real[CJ_VR_INITIAL_ANGLE];
    c->core.y[1] = c->core.real[CJ_VR_INITIAL_VELOCITY];
    c->core.phase = CJ_PHASE_RUNNING;
    cj_log(c, CJ_OK, "initialised (%s): torque law %s, gravity %s, theta %.17g rad, omega %.17g rad/s at t = %.17g s%s",
           c->model_exchange ? "model exchange" : "co-simulation",
           c->core.params.torque_law == CJ_LAW_CABLE ? "cable" : "polynomial",
           gravity_name(c->core.params.gravity_mode), c->core.y[0], c->core.y[1], c->core.time,
           c->model_exchange ? "" : ", RK4 steps of at most internal_step");
    return CJ_OK;
}

cj_status cj_terminate(cj_instance *c) {
    if (c->core.phase != CJ_PHASE_RUNNING && c->core.phase != CJ_PHASE_ERROR)
        return CJ_FAIL(c, "terminate is allowed only after initialization");
    c->core.phase = CJ_PHASE_TERMINATED;
    return CJ_OK;
}

cj_status cj_reset(cj_instance *c) {
    reset_core(&c->core); /* as if just instantiated: start values back */
    return CJ_OK;
}

/* ---- values ------------------------------------------------------------------------ */
static cj_status check_vr(cj_instance *c, unsigned int vr, int kinds) {
    if (vr >= CJ_N_VARS || !(cj_var_type[vr] & kinds))
        return CJ_FAIL(c, "value reference %u is not a variable of the type this function reads or writes", vr);
    return CJ_OK;
}

/* The parameters and state now: after initialization the checked ones; before (a master reading
 * outputs in initialization mode, as the InitialUnknowns allow) the current start values.
 * 0 when those are not a valid parameter set. */
static int active_model(const cj_instance *c, cj_params *p, double y[2]) {
    char msg[256];
    if (c->core.phase == CJ_PHASE_RUNNING || c->core.phase == CJ_PHASE_TERMINATED) {
        *p = c->core.params;
        y[0] = c->core.y[0];
        y[1] = c->core.y[1];
        return 1;
    }
    if (c->core.phase == CJ_PHASE_ERROR) return 0;
    y[0] = c->core.real[CJ_VR_INITIAL_ANGLE];
    y[1] = c->core.real[CJ_VR_INITIAL_VELOCITY];
    return cj_params_from_values(p, c->core.real, c->core.integer, msg, sizeof msg);
}

static void current_outputs(const cj_instance *c, cj_outputs *out) {
    cj_inputs u = current_inputs(&c->core);
    cj_params p;
    double y[2];
    if (active_model(c, &p, y)) {
        cj_compute_outputs(&p, &u, c->core.time, y, out);
        return;
    }
    out->theta = out->omega = out->alpha = out->joint_torque = out->input_power = NAN;
}

cj_status cj_get_real(cj_instance *c, unsigned int vr, double *value, cj_output_cache *cache) {
    if (c->fmi3 && vr == CJ_VR_TIME) {
        *value = c->core.time;
        return CJ_OK;
    }
    if (check_vr(c, vr, CJ_REAL) != CJ_OK) return CJ_ERROR;
    if (cj_var_causality[vr] != CJ_OUTPUT) {
        *value = c->core.real[vr];
        return CJ_OK;
    }
    if (!cache->valid) {
        current_outputs(c, &cache->out);
        cache->valid = 1;
    }
    switch (vr) {
    case CJ_VR_THETA: *value = cache->out.theta; break;
    case CJ_VR_OMEGA: *value = cache->out.omega; break;
    case CJ_VR_ALPHA: *value = cache->out.alpha; break;
    case CJ_VR_JOINT_TORQUE: *value = cache->out.joint_torque; break;
    default: *value = cache->out.input_power; break;
    }
    return CJ_OK;
}

static cj_status check_settable(cj_instance *c, unsigned int vr) {
    if (cj_var_causality[vr] == CJ_OUTPUT) return CJ_FAIL(c, "%s is an output and cannot be set", cj_var_name[vr]);
    if (cj_var_causality[vr] == CJ_PARAMETER && c->core.phase != CJ_PHASE_INSTANTIATED
        && c->core.phase != CJ_PHASE_INITIALIZATION)
        return CJ_FAIL(c, "%s is a fixed parameter and cannot be set after initialisation", cj_var_name[vr]);
    return CJ_OK;
}

cj_status cj_set_real(cj_instance *c, unsigned int vr, double value) {
    if (check_vr(c, vr, CJ_REAL) != CJ_OK || check_settable(c, vr) != CJ_OK) return CJ_ERROR;
    c->core.real[vr] = value;
    return CJ_OK;
}

cj_status cj_get_integer(cj_instance *c, unsigned int vr, int kinds, long long *value) {
    if (check_vr(c, vr, kinds) != CJ_OK) return CJ_ERROR;
    *value = c->core.integer[vr];
    return CJ_OK;
}

cj_status cj_set_integer(cj_instance *c, unsigned int vr, int kinds, long long value) {
    if (check_vr(c, vr, kinds) != CJ_OK || check_settable(c, vr) != CJ_OK) return CJ_ERROR;
    if (value < -2147483647LL || value > 2147483647LL)
        return CJ_FAIL(c, "%s must be %s, got %.17g", cj_var_name[vr], cj_bound_text[vr], (double)value);
    c->core.integer[vr] = (int)value;
    return CJ_OK;
}

cj_status cj_no_variables(cj_instance *c, size_t n, const char *type_name) {
    return n == 0 ? CJ_OK : CJ_FAIL(c, "this FMU has no %s variables", type_name);
}

/* ---- co-simulation ----------------------------------------------------------------- */
static int same_time(double a, double b) {
    double scale = fabs(a) > 1.0 ? fabs(a) : 1.0;
    return fabs(a - b) <= CJ_TIME_TOLERANCE * scale;
}

cj_status cj_do_step(cj_instance *c, double t, double h) {
    double t_end, steps;
    if (c->model_exchange) return CJ_FAIL(c, "doStep on an instance made for model exchange");
    if (c->core.phase != CJ_PHASE_RUNNING)
        return CJ_FAIL(c, "doStep before initialisation, after termination or after an error");
    if (!(h > 0) || !isfinite(h)) return CJ_FAIL(c, "the communication step size must be > 0 s, got %.17g", h);
    if (!isfinite(t) || !same_time(t, c->core.time))
        return CJ_FAIL(c, "currentCommunicationPoint %.17g s is not the FMU's time %.17g s", t, c->core.time);
    t_end = t + h;
    if (c->core.stop_defined && t_end > c->core.stop_time && !same_time(t_end, c->core.stop_time))
        return CJ_FAIL(c, "a step of %.17g s from %.17g s goes past the stop time %.17g s", h, t, c->core.stop_time);
    steps = cj_rk4_step_count(&c->core.params, h);
    if (steps > CJ_MAX_RK4_STEPS)
        return CJ_FAIL(c, "a communication step of %.17g s would take %.3g RK4 steps of internal_step %.17g s "
                          "(at most %.0f): raise internal_step or shorten the step",
                       h, steps, c->core.params.internal_step, CJ_MAX_RK4_STEPS);
#ifndef CJ_EMPTY_STEP
    {
        double y[2];
        cj_inputs u = current_inputs(&c->core);
        y[0] = c->core.y[0];
        y[1] = c->core.y[1];
        cj_advance(&c->core.params, &u, t, y, t_end);
        if (!isfinite(y[0]) || !isfinite(y[1])) {
            c->core.phase = CJ_PHASE_ERROR;
            return CJ_FAIL(c, "state became non-finite in the step from t = %.17g s", t);
        }
        c->core.y[0] = y[0];
        c->core.y[1] = y[1];
    }
#endif
    c->core.time = t_end;
    return CJ_OK;
}

/* ---- model exchange ---------------------------------------------------------------- */
cj_status cj_me_check(cj_instance *c, const char *function) {
    if (!c->model_exchange) return CJ_FAIL(c, "%s on an instance made for co-simulation", function);
    if (c->core.phase != CJ_PHASE_RUNNING) return CJ_FAIL(c, "%s outside event or continuous-time mode", function);
    return CJ_OK;
}

cj_status cj_set_time(cj_instance *c, double t) {
    if (cj_me_check(c, "setTime") != CJ_OK) return CJ_ERROR;
    if (!isfinite(t)) return CJ_FAIL(c, "setTime: the time must be finite, got %g", t);
    c->core.time = t;
    return CJ_OK;
}

static cj_status check_n_states(cj_instance *c, size_t n, const double *array) {
    if (n != CJ_N_STATES) return CJ_FAIL(c, "this FMU has %d continuous states, not %u", CJ_N_STATES, (unsigned)n);
    if (array == NULL) return CJ_FAIL(c, "null array for the continuous states");
    return CJ_OK;
}

cj_status cj_set_states(cj_instance *c, const double *x, size_t n) {
    if (cj_me_check(c, "setContinuousStates") != CJ_OK || check_n_states(c, n, x) != CJ_OK) return CJ_ERROR;
    c->core.y[0] = x[0];
    c->core.y[1] = x[1];
    return CJ_OK;
}

cj_status cj_get_states(cj_instance *c, double *x, size_t n) {
    cj_params p;
    if (check_n_states(c, n, x) != CJ_OK) return CJ_ERROR;
    if (!active_model(c, &p, x)) x[0] = x[1] = NAN;
    return CJ_OK;
}

cj_status cj_get_derivatives(cj_instance *c, double *dx, size_t n) {
    cj_params p;
    double y[2];
    cj_inputs u = current_inputs(&c->core);
    if (check_n_states(c, n, dx) != CJ_OK) return CJ_ERROR;
    if (!active_model(c, &p, y)) return CJ_FAIL(c, "derivatives asked for before a valid parameter set");
    cj_rhs(&p, &u, c->core.time, y, dx);
    return CJ_OK;
}

cj_status cj_get_nominals(cj_instance *c, double *x, size_t n) {
    if (check_n_states(c, n, x) != CJ_OK) return CJ_ERROR;
    x[0] = x[1] = 1.0;
    return CJ_OK;
}

/* ---- FMU state --------------------------------------------------------------------- */
cj_status cj_state_get(cj_instance *c, void **state) {
    cj_core *snap;
    if (state == NULL) return CJ_FAIL(c, "getFMUstate: null state pointer");
    snap = (cj_core *)(*state ? *state : malloc(sizeof(cj_core)));
    if (snap == NULL) return CJ_FAIL(c, "out of memory for an FMU state");
    *snap = c->core;
    *state = snap;
    return CJ_OK;
}

cj_status cj_state_set(cj_instance *c, const void *state) {
    if (state == NULL) return CJ_FAIL(c, "setFMUstate: null state");
    c->core = *(const cj_core *)state;
    return CJ_OK;
}

void cj_state_free(void **state) {
    if (state != NULL) {
        free(*state);
        *state = NULL;
    }
}

size_t cj_serialized_size(void) { return sizeof(cj_serialized); }

cj_status cj_state_serialize(cj_instance *c, const void *state, unsigned char *bytes, size_t size) {
    cj_serialized s;
    if (state == NULL || bytes == NULL || size < sizeof s)
        return CJ_FAIL(c, "serializeFMUstate: null state or buffer too small");
    memset(&s, 0, sizeof s);
    s.magic = CJ_STATE_MAGIC;
    s.size = (unsigned int)sizeof s;
    s.core = *(const cj_core *)state;
    memcpy(bytes, &s, sizeof s);
    return CJ_OK;
}

cj_status cj_state_deserialize(cj_instance *c, const unsigned char *bytes, size_t size, void **state) {
    cj_serialized s;
    cj_core *snap;
    if (state == NULL) return CJ_FAIL(c, "deserializeFMUstate: null state pointer");
    if (bytes == NULL || size != sizeof s)
        return CJ_FAIL(c, "a serialized FMU state of this FMU has %u bytes, got %u", (unsigned)sizeof s, (unsigned)size);
    memcpy(&s, bytes, sizeof s);
    if (s.magic != CJ_STATE_MAGIC || s.size != sizeof s) return CJ_FAIL(c, "not a serialized state of this FMU");
    snap = (cj_core *)(*state ? *state : malloc(sizeof(cj_core)));
    if (snap == NULL) return CJ_FAIL(c, "out of memory for an FMU state");
    *snap = s.core;
    *state = snap;
    return CJ_OK;
}
