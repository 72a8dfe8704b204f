/* FMI 2.0 API of the joint FMU (co-simulation and model exchange): a thin wrapper over cj_instance.
 *
 * Built with -fvisibility=hidden (or as a DLL): only the fmi2 functions (FMI2_Export) are exported.
 */
#include "fmi2Functions.h"
#include "cj_instance.h"

#include <stddef.h>

#define S ((cj_instance *)comp)
#define RET(expr) return (fmi2Status)(expr)
/* nvr > 0 with a null array is refused, not dereferenced */
#define ARRAYS(vr, nvr, values)                                                                   \
    do {                                                                                        \
        if ((nvr) > 0 && ((vr) == NULL || (values) == NULL)) {                                  \
            cj_log(S, CJ_ERROR, "null value-reference or value array for %u variables", (unsigned)(nvr)); \
            return fmi2Error;                                                                     \
        }                                                                                       \
    } while (0)
#define NULL_CHECK(comp) do { if ((comp) == NULL) return fmi2Error; } while (0)

static void emit2(const cj_instance *c, cj_status status, const char *category, const char *message) {
    fmi2CallbackLogger logger = (fmi2CallbackLogger)c->host_logger;
    logger((fmi2ComponentEnvironment)c->host_environment, c->name, (fmi2Status)status, category, "%s", message);
}

/* ---- common functions ---------------------------------------------------------- */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t n, const fmi2String categories[]) {
    NULL_CHECK(comp);
    RET(cj_set_debug_logging(S, loggingOn != fmi2False, n, categories));
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)resources; (void)visible;
    return cj_instantiate(name, guid, type == fmi2ModelExchange, 0, emit2,
                          functions ? (cj_function)functions->logger : NULL,
                          functions ? functions->componentEnvironment : NULL, loggingOn != fmi2False);
}

void fmi2FreeInstance(fmi2Component comp) { cj_free(S); }

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined; (void)tolerance;
    NULL_CHECK(comp);
    RET(cj_setup_experiment(S, startTime, stopTimeDefined != fmi2False, stopTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) { NULL_CHECK(comp); RET(cj_enter_initialization(S)); }
fmi2Status fmi2ExitInitializationMode(fmi2Component comp) { NULL_CHECK(comp); RET(cj_exit_initialization(S)); }
fmi2Status fmi2Terminate(fmi2Component comp) { NULL_CHECK(comp); RET(cj_terminate(S)); }
fmi2Status fmi2Reset(fmi2Component comp) { NULL_CHECK(comp); RET(cj_reset(S)); }

/* ---- get / set ------------------------------------------------------------------- */
fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    cj_output_cache cache;
    size_t i;
    NULL_CHECK(comp);
    ARRAYS(vr, nvr, value);
    cache.valid = 0;
    for (i = 0; i < nvr; i++)
        if (cj_get_real(S, vr[i], &value[i], &cache) != CJ_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    size_t i;
    long long v;
    NULL_CHECK(comp);
    ARRAYS(vr, nvr, value);
    for (i = 0; i < nvr; i++) {
        if (cj_get_integer(S, vr[i], CJ_INTEGER | CJ_ENUMERATION, &v) != CJ_OK) return fmi2Error;
        value[i] = (fmi2Integer)v;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    size_t i;
    NULL_CHECK(comp);
    ARRAYS(vr, nvr, value);
    for (i = 0; i < nvr; i++)
        if (cj_set_real(S, vr[i], value[i]) != CJ_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    size_t i;
    NULL_CHECK(comp);
    ARRAYS(vr, nvr, value);
    for (i = 0; i < nvr; i++)
        if (cj_set_integer(S, vr[i], CJ_INTEGER | CJ_ENUMERATION, value[i]) != CJ_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    (void)vr; (void)value; NULL_CHECK(comp); RET(cj_no_variables(S, nvr, "Boolean"));
}
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)vr; (void)value; NULL_CHECK(comp); RET(cj_no_variables(S, nvr, "String"));
}
fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    (void)vr; (void)value; NULL_CHECK(comp); RET(cj_no_variables(S, nvr, "Boolean"));
}
fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)vr; (void)value; NULL_CHECK(comp); RET(cj_no_variables(S, nvr, "String"));
}

/* ---- FMU state ------------------------------------------------------------------- */
fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) { NULL_CHECK(comp); RET(cj_state_get(S, state)); }
fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) { NULL_CHECK(comp); RET(cj_state_set(S, state)); }
fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) { (void)comp; cj_state_free(state); return fmi2OK; }

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)comp; (void)state;
    *size = cj_serialized_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    NULL_CHECK(comp);
    RET(cj_state_serialize(S, state, (unsigned char *)bytes, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    NULL_CHECK(comp);
    RET(cj_state_deserialize(S, (const unsigned char *)bytes, size, state));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    (void)vUnknown; (void)nUnknown; (void)vKnown; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "directional derivatives are not provided");
    return fmi2Error;
}

/* ---- model exchange ---------------------------------------------------------------- */
fmi2Status fmi2EnterEventMode(fmi2Component comp) { NULL_CHECK(comp); RET(cj_me_check(S, "fmi2EnterEventMode")); }

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    NULL_CHECK(comp);
    if (cj_me_check(S, "fmi2NewDiscreteStates") != CJ_OK || info == NULL) return fmi2Error;
    info->newDiscreteStatesNeeded = fmi2False; /* the joint has no events */
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    NULL_CHECK(comp);
    RET(cj_me_check(S, "fmi2EnterContinuousTimeMode"));
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    NULL_CHECK(comp);
    if (cj_me_check(S, "fmi2CompletedIntegratorStep") != CJ_OK || !enterEventMode || !terminateSimulation)
        return fmi2Error;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) { NULL_CHECK(comp); RET(cj_set_time(S, time)); }

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    NULL_CHECK(comp);
    RET(cj_set_states(S, x, nx));
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx) {
    NULL_CHECK(comp);
    RET(cj_get_derivatives(S, derivatives, nx));
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators;
    NULL_CHECK(comp);
    if (ni != 0) {
        cj_log(S, CJ_ERROR, "this FMU has no event indicators, not %u", (unsigned)ni);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    NULL_CHECK(comp);
    RET(cj_get_states(S, x, nx));
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx) {
    NULL_CHECK(comp);
    RET(cj_get_nominals(S, x_nominal, nx));
}

/* ---- co-simulation ----------------------------------------------------------------- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)nvr; (void)order; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "input derivatives are not supported (inputs are held constant)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)nvr; (void)order; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "output derivatives are not provided");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    NULL_CHECK(comp);
    RET(cj_do_step(S, t, h));
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "fmi2DoStep is synchronous; nothing to cancel");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    (void)s; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "fmi2GetStatus: no asynchronous step");
    return fmi2Error;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    NULL_CHECK(comp);
    if (s == fmi2LastSuccessfulTime) {
        *value = S->core.time;
        return fmi2OK;
    }
    cj_log(S, CJ_ERROR, "fmi2GetRealStatus: unsupported status kind");
    return fmi2Error;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "fmi2GetIntegerStatus: unsupported");
    return fmi2Error;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "fmi2GetBooleanStatus: unsupported");
    return fmi2Error;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    (void)s; (void)value;
    NULL_CHECK(comp);
    cj_log(S, CJ_ERROR, "fmi2GetStringStatus: unsupported");
    return fmi2Error;
}
