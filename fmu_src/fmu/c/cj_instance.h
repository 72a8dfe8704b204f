/* One joint-FMU instance, independent of the FMI version: the state machine, the values by
 * value reference, the call checks, co-simulation steps and the model-exchange interface.
 * fmi2_functions.c and fmi3_functions.c are thin wrappers that translate their API to this.
 *
 * Statuses have the numbers FMI 2.0 and 3.0 share (OK 0 ... Fatal 4). Messages go through
 * the wrapper's emit function, filtered by the log categories (logStatusError,
 * logStatusWarning, logInfo; logAll switches all three).
 */
#ifndef CJ_INSTANCE_H
#define CJ_INSTANCE_H

#include "cj_interface.h"
#include "cj_model.h"

#include <stddef.h>

typedef enum { CJ_OK = 0, CJ_WARNING = 1, CJ_DISCARD = 2, CJ_ERROR = 3, CJ_FATAL = 4 } cj_status;

typedef enum {
    CJ_PHASE_INSTANTIATED, CJ_PHASE_INITIALIZATION, CJ_PHASE_RUNNING, CJ_PHASE_TERMINATED, CJ_PHASE_ERROR
} cj_phase;

/* The largest number of RK4 steps one communication step may take (about a second of work):
 * more is refused at once instead of hanging the host (e.g. internal_step far below the step). */
#define CJ_MAX_RK4_STEPS 1.0e7
/* Communication points closer than this (relative to max(1, |t|)) are the same time. */
#define CJ_TIME_TOLERANCE 1.0e-9

/* Everything an FMU state snapshot holds: plain data, copied by assignment. */
typedef struct {
    cj_phase phase;
    double real[CJ_N_VARS];
    int integer[CJ_N_VARS];
    double time;
    double y[2];
    int stop_defined;
    double stop_time;
    cj_params params;
} cj_core;

typedef struct cj_instance cj_instance;
typedef void (*cj_function)(void);
/* Hands a formatted message to the host's logger (the wrapper knows its signature). */
typedef void (*cj_emit)(const cj_instance *c, cj_status status, const char *category, const char *message);

struct cj_instance {
    char *name;
    int model_exchange; /* instantiated for model exchange, else co-simulation */
    int fmi3;           /* the FMI 3.0 wrapper: also answers the `time` variable */
    cj_emit emit;
    cj_function host_logger; /* the host's logger, called by emit */
    void *host_environment;
    int log_error, log_warning, log_info;
    cj_core core;
};

/* Outputs computed once per get call (the wrapper keeps one of these on its stack). */
typedef struct {
    int valid;
    cj_outputs out;
} cj_output_cache;

/* NULL, with the reason logged, when the token is not this binary's or memory runs out. */
cj_instance *cj_instantiate(const char *name, const char *token, int model_exchange, int fmi3, cj_emit emit,
                            cj_function host_logger, void *host_environment, int logging_on);
void cj_free(cj_instance *c);
void cj_log(const cj_instance *c, cj_status status, const char *fmt, ...);
cj_status cj_set_debug_logging(cj_instance *c, int on, size_t n, const char *const categories[]);

cj_status cj_setup_experiment(cj_instance *c, double start, int stop_defined, double stop);
cj_status cj_enter_initialization(cj_instance *c);
cj_status cj_exit_initialization(cj_instance *c);
cj_status cj_terminate(cj_instance *c);
cj_status cj_reset(cj_instance *c);

/* kinds: a mask of cj_type that the calling getter/setter may touch */
cj_status cj_get_real(cj_instance *c, unsigned int vr, double *value, cj_output_cache *cache);
cj_status cj_set_real(cj_instance *c, unsigned int vr, double value);
cj_status cj_get_integer(cj_instance *c, unsigned int vr, int kinds, long long *value);
cj_status cj_set_integer(cj_instance *c, unsigned int vr, int kinds, long long value);
cj_status cj_no_variables(cj_instance *c, size_t n, const char *type_name);

/* Co-simulation: one communication step from t to t + h (the call checks of the Reference FMUs). */
cj_status cj_do_step(cj_instance *c, double t, double h);

/* Model exchange: 2 continuous states (theta, omega), no event indicators. */
#define CJ_N_STATES 2
cj_status cj_me_check(cj_instance *c, const char *function);
cj_status cj_set_time(cj_instance *c, double t);
cj_status cj_set_states(cj_instance *c, const double *x, size_t n);
cj_status cj_get_states(cj_instance *c, double *x, size_t n);
cj_status cj_get_derivatives(cj_instance *c, double *dx, size_t n);
cj_status cj_get_nominals(cj_instance *c, double *x, size_t n);

/* FMU states: snapshots of cj_core, serialised with a magic number and size. */
cj_status cj_state_get(cj_instance *c, void **state);
cj_status cj_state_set(cj_instance *c, const void *state);
void cj_state_free(void **state);
size_t cj_serialized_size(void);
cj_status cj_state_serialize(cj_instance *c, const void *state, unsigned char *bytes, size_t size);
cj_status cj_state_deserialize(cj_instance *c, const unsigned char *bytes, size_t size, void **state);

#endif
