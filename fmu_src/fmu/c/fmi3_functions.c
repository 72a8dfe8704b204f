/* FMI 3.0 API of the joint FMU (co-simulation and model exchange): a thin wrapper over cj_instance.
 *
 * Real variables are Float64, cable_N is Int32, gravity_mode and torque_law are enumerations
 * (read and written as Int64), `time` is value reference CJ_VR_TIME. No clocks, no event
 * mode in co-simulation, no scheduled execution: those functions refuse with a reason.
 */
#include "fmi3Functions.h"
#include "cj_instance.h"

#include <stddef.h>

#define S ((cj_instance *)instance)
#define RET(expr) return (fmi3Status)(expr)
/* nvr > 0 with a null array is refused, not dereferenced */
#define ARRAYS(vr, nvr, values)                                                                   \
    do {                                                                                        \
        if ((nvr) > 0 && ((vr) == NULL || (values) == NULL)) {                                  \
            cj_log(S, CJ_ERROR, "null value-reference or value array for %u variables", (unsigned)(nvr)); \
            return fmi3Error;                                                                     \
        }                                                                                       \
    } while (0)
#define NULL_CHECK(instance) do { if ((instance) == NULL) return fmi3Error; } while (0)

static void emit3(const cj_instance *c, cj_status status, const char *category, const char *message) {
    fmi3LogMessageCallback logger = (fmi3LogMessageCallback)c->host_logger;
    logger((fmi3InstanceEnvironment)c->host_environment, (fmi3Status)status, category, message);
}

static fmi3Status refuse(fmi3Instance instance, const char *what) {
    NULL_CHECK(instance);
    cj_log(S, CJ_ERROR, "%s is not supported by this FMU", what);
    return fmi3Error;
}

static fmi3Status check_counts(fmi3Instance instance, size_t nvr, size_t nValues) {
    if (nvr != nValues) {
        cj_log(S, CJ_ERROR, "all variables of this FMU are scalars: nValues must equal nValueReferences (%u), got %u",
               (unsigned)nvr, (unsigned)nValues);
        return fmi3Error;
    }
    return fmi3OK;
}

/* ---- common functions ---------------------------------------------------------- */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    NULL_CHECK(instance);
    RET(cj_set_debug_logging(S, loggingOn != fmi3False, nCategories, categories));
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)resourcePath; (void)visible;
    return cj_instantiate(instanceName, instantiationToken, 1, 1, emit3, (cj_function)logMessage,
                          instanceEnvironment, loggingOn != fmi3False);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    cj_instance *c = cj_instantiate(instanceName, instantiationToken, 0, 1, emit3, (cj_function)logMessage,
                                    instanceEnvironment, loggingOn != fmi3False);
    if (c != NULL && eventModeUsed) {
        cj_log(c, CJ_ERROR, "event mode in co-simulation is not supported (hasEventMode=\"false\")");
        cj_free(c);
        return NULL;
    }
    return c;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage != NULL)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "scheduled execution is not supported");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { cj_free(S); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined; (void)tolerance;
    NULL_CHECK(instance);
    if (cj_setup_experiment(S, startTime, stopTimeDefined != fmi3False, stopTime) != CJ_OK) return fmi3Error;
    RET(cj_enter_initialization(S));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) { NULL_CHECK(instance); RET(cj_exit_initialization(S)); }
fmi3Status fmi3EnterEventMode(fmi3Instance instance) { NULL_CHECK(instance); RET(cj_me_check(S, "fmi3EnterEventMode")); }
fmi3Status fmi3Terminate(fmi3Instance instance) { NULL_CHECK(instance); RET(cj_terminate(S)); }
fmi3Status fmi3Reset(fmi3Instance instance) { NULL_CHECK(instance); RET(cj_reset(S)); }

/* ---- get / set ------------------------------------------------------------------- */
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    cj_output_cache cache;
    size_t i;
    NULL_CHECK(instance);
    ARRAYS(vr, nvr, values);
    if (check_counts(instance, nvr, nValues) != fmi3OK) return fmi3Error;
    cache.valid = 0;
    for (i = 0; i < nvr; i++)
        if (cj_get_real(S, vr[i], &values[i], &cache) != CJ_OK) return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    size_t i;
    NULL_CHECK(instance);
    ARRAYS(vr, nvr, values);
    if (check_counts(instance, nvr, nValues) != fmi3OK) return fmi3Error;
    for (i = 0; i < nvr; i++) {
        if (vr[i] == CJ_VR_TIME) {
            cj_log(S, CJ_ERROR, "time is the independent variable and cannot be set");
            return fmi3Error;
        }
        if (cj_set_real(S, vr[i], values[i]) != CJ_OK) return fmi3Error;
    }
    return fmi3OK;
}

/* Int32 (cable_N) and Int64 (the enumerations) share one body. */
#define CJ_INTEGER_ACCESS(TYPE, KIND)                                                                         \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3##TYPE values[], \
                             size_t nValues) {                                                                \
        size_t i;                                                                                             \
        long long v;                                                                                          \
        NULL_CHECK(instance);                                                                                 \
        ARRAYS(vr, nvr, values);                                                                              \
        if (check_counts(instance, nvr, nValues) != fmi3OK) return fmi3Error;                                 \
        for (i = 0; i < nvr; i++) {                                                                           \
            if (cj_get_integer(S, vr[i], KIND, &v) != CJ_OK) return fmi3Error;                                \
            values[i] = (fmi3##TYPE)v;                                                                        \
        }                                                                                                     \
        return fmi3OK;                                                                                        \
    }                                                                                                         \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             const fmi3##TYPE values[], size_t nValues) {                                     \
        size_t i;                                                                                             \
        NULL_CHECK(instance);                                                                                 \
        ARRAYS(vr, nvr, values);                                                                              \
        if (check_counts(instance, nvr, nValues) != fmi3OK) return fmi3Error;                                 \
        for (i = 0; i < nvr; i++)                                                                             \
            if (cj_set_integer(S, vr[i], KIND, (long long)values[i]) != CJ_OK) return fmi3Error;              \
        return fmi3OK;                                                                                        \
    }
CJ_INTEGER_ACCESS(Int32, CJ_INTEGER)
CJ_INTEGER_ACCESS(Int64, CJ_ENUMERATION)

/* Types this FMU has no variable of: nothing to read or write. */
#define CJ_NO_ACCESS(TYPE)                                                                                    \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3##TYPE values[], \
                             size_t nValues) {                                                                \
        (void)vr; (void)values; (void)nValues;                                                                \
        NULL_CHECK(instance);                                                                                 \
        RET(cj_no_variables(S, nvr, #TYPE));                                                                  \
    }                                                                                                         \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             const fmi3##TYPE values[], size_t nValues) {                                     \
        (void)vr; (void)values; (void)nValues;                                                                \
        NULL_CHECK(instance);                                                                                 \
        RET(cj_no_variables(S, nvr, #TYPE));                                                                  \
    }
CJ_NO_ACCESS(Float32)
CJ_NO_ACCESS(Int8)
CJ_NO_ACCESS(UInt8)
CJ_NO_ACCESS(Int16)
CJ_NO_ACCESS(UInt16)
CJ_NO_ACCESS(UInt32)
CJ_NO_ACCESS(UInt64)
CJ_NO_ACCESS(Boolean)
CJ_NO_ACCESS(String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    NULL_CHECK(instance);
    RET(cj_no_variables(S, nvr, "Binary"));
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    NULL_CHECK(instance);
    RET(cj_no_variables(S, nvr, "Binary"));
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)vr; (void)values;
    NULL_CHECK(instance);
    RET(cj_no_variables(S, nvr, "Clock"));
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)vr; (void)values;
    NULL_CHECK(instance);
    RET(cj_no_variables(S, nvr, "Clock"));
}

/* ---- dependencies, FMU state, derivatives ----------------------------------------- */
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference; (void)nDependencies;
    return refuse(instance, "fmi3GetNumberOfVariableDependencies (the model description lists them)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    return refuse(instance, "fmi3GetVariableDependencies (the model description lists them)");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state) { NULL_CHECK(instance); RET(cj_state_get(S, state)); }
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state) { NULL_CHECK(instance); RET(cj_state_set(S, state)); }
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state) { (void)instance; cj_state_free(state); return fmi3OK; }

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size) {
    (void)instance; (void)state;
    *size = cj_serialized_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte serializedState[], size_t size) {
    NULL_CHECK(instance);
    RET(cj_state_serialize(S, state, (unsigned char *)serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *state) {
    NULL_CHECK(instance);
    RET(cj_state_deserialize(S, (const unsigned char *)serializedState, size, state));
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(instance, "fmi3GetDirectionalDerivative");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    return refuse(instance, "fmi3GetAdjointDerivative");
}

/* ---- configuration mode and clocks: none ------------------------------------------ */
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return refuse(instance, "configuration mode"); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return refuse(instance, "configuration mode"); }

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    return refuse(instance, "clocks");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    return refuse(instance, "clocks");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[]) {
    (void)vr; (void)nvr; (void)shifts;
    return refuse(instance, "clocks");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "clocks");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    (void)vr; (void)nvr; (void)intervals;
    return refuse(instance, "clocks");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "clocks");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    (void)vr; (void)nvr; (void)shifts;
    return refuse(instance, "clocks");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "clocks");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { NULL_CHECK(instance); return fmi3OK; }

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    NULL_CHECK(instance);
    if (cj_me_check(S, "fmi3UpdateDiscreteStates") != CJ_OK || !discreteStatesNeedUpdate || !terminateSimulation
        || !nominalsOfContinuousStatesChanged || !valuesOfContinuousStatesChanged || !nextEventTimeDefined
        || !nextEventTime)
        return fmi3Error;
    *discreteStatesNeedUpdate = fmi3False; /* the joint has no events */
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return fmi3OK;
}

/* ---- model exchange ---------------------------------------------------------------- */
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    NULL_CHECK(instance);
    RET(cj_me_check(S, "fmi3EnterContinuousTimeMode"));
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    NULL_CHECK(instance);
    if (cj_me_check(S, "fmi3CompletedIntegratorStep") != CJ_OK || !enterEventMode || !terminateSimulation)
        return fmi3Error;
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) { NULL_CHECK(instance); RET(cj_set_time(S, time)); }

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    NULL_CHECK(instance);
    RET(cj_set_states(S, continuousStates, nContinuousStates));
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    NULL_CHECK(instance);
    RET(cj_get_derivatives(S, derivatives, nContinuousStates));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    (void)eventIndicators;
    NULL_CHECK(instance);
    if (nEventIndicators != 0) {
        cj_log(S, CJ_ERROR, "this FMU has no event indicators, not %u", (unsigned)nEventIndicators);
        return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    NULL_CHECK(instance);
    RET(cj_get_states(S, continuousStates, nContinuousStates));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates) {
    NULL_CHECK(instance);
    RET(cj_get_nominals(S, nominals, nContinuousStates));
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    NULL_CHECK(instance);
    NULL_CHECK(nEventIndicators);
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    NULL_CHECK(instance);
    NULL_CHECK(nContinuousStates);
    *nContinuousStates = CJ_N_STATES;
    return fmi3OK;
}

/* ---- co-simulation ----------------------------------------------------------------- */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterStepMode (no event mode in co-simulation: step mode follows initialization)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues;
    return refuse(instance, "fmi3GetOutputDerivatives");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    cj_status status;
    (void)noSetFMUStatePriorToCurrentPoint;
    NULL_CHECK(instance);
    status = cj_do_step(S, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = S->core.time;
    RET(status);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference; (void)activationTime;
    return refuse(instance, "scheduled execution");
}
