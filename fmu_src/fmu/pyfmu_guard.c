/* A guard in front of pythonfmu 0.7's binary in CompliantJointPy.fmu (Linux).
 *
 * The FMU's binaries/linux64/CompliantJointPy.so is this file; pythonfmu's own library sits
 * beside it as PYFMU_INNER and is opened on the first fmi2Instantiate. Every FMI function is
 * forwarded, and the guard adds what pythonfmu 0.7's C++ lacks:
 *
 * - libpython: pythonfmu's library does not link libpython, so in a C/C++ host that has not
 *   loaded one it crashes on its first Python call. The guard looks for the Python C API in
 *   the process and, if there is none, opens the libpython of the Python that built the FMU
 *   (PYFMU_LIBPYTHON_PATH, the build machine's path, then its soname PYFMU_LIBPYTHON) with RTLD_GLOBAL. If that
 *   fails too, fmi2Instantiate logs why and what to do, and returns NULL.
 * - NULL instances: pythonfmu dereferences the component unchecked; hosts that ignore a failed
 *   fmi2Instantiate (ecos does) then crash. Here every call on NULL returns fmi2Error.
 * - fmi2Error for recoverable errors: pythonfmu reports every Python exception as fmi2Fatal.
 *   The slave (fmu_src/fmu/slave.py) logs the reason of an error that leaves the instance
 *   usable with the category PYFMU_RECOVERABLE and status fmi2Error first; a call during which
 *   that happened returns fmi2Error, and pythonfmu's follow-up "Fatal py exception" message is
 *   dropped (its reason was just logged).
 * - logging: pythonfmu forwards nothing unless loggingOn, not even the reason of a failure.
 *   pythonfmu is instantiated with logging on; the guard forwards warnings and worse always
 *   (as the Reference FMUs do) and the rest only as the host asked (loggingOn, categories).
 *
 * Plain C99 + POSIX dlfcn; compiled by fmu_src/build/python_fmu.py against the FMI 2.0 headers.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifndef PYFMU_INNER
#define PYFMU_INNER "pythonfmu_CompliantJointPy.so"
#endif
#ifndef PYFMU_LIBPYTHON
#define PYFMU_LIBPYTHON ""
#endif
#ifndef PYFMU_LIBPYTHON_PATH
#define PYFMU_LIBPYTHON_PATH ""
#endif
#define PYFMU_RECOVERABLE "logStatusError"
#define PYFMU_FATAL_PREFIX "Fatal py exception encountered"

/* ---- pythonfmu's functions ------------------------------------------------------------- */
static struct {
    fmi2SetDebugLoggingTYPE *setDebugLogging;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInitializationMode;
    fmi2ExitInitializationModeTYPE *exitInitializationMode;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2GetRealTYPE *getReal;
    fmi2GetIntegerTYPE *getInteger;
    fmi2GetBooleanTYPE *getBoolean;
    fmi2GetStringTYPE *getString;
    fmi2SetRealTYPE *setReal;
    fmi2SetIntegerTYPE *setInteger;
    fmi2SetBooleanTYPE *setBoolean;
    fmi2SetStringTYPE *setString;
    fmi2GetFMUstateTYPE *getFMUstate;
    fmi2SetFMUstateTYPE *setFMUstate;
    fmi2FreeFMUstateTYPE *freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *deSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *getDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *setRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *getRealOutputDerivatives;
    fmi2DoStepTYPE *doStep;
    fmi2CancelStepTYPE *cancelStep;
    fmi2GetStatusTYPE *getStatus;
    fmi2GetRealStatusTYPE *getRealStatus;
    fmi2GetIntegerStatusTYPE *getIntegerStatus;
    fmi2GetBooleanStatusTYPE *getBooleanStatus;
    fmi2GetStringStatusTYPE *getStringStatus;
} inner;

static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static char load_error[2048]; /* empty after a successful load */

static void load_inner(void) {
    Dl_info self;
    char path[4096];
    void *lib;
    char *slash;
    if (!dlsym(RTLD_DEFAULT, "Py_IsInitialized")) { /* no Python C API in this process yet */
        const char *names[2] = {PYFMU_LIBPYTHON_PATH, PYFMU_LIBPYTHON}; /* the building Python first */
        const char *why = "this Python has no shared libpython";
        int i, found = 0;
        for (i = 0; i < 2 && !found; i++) {
            if (names[i][0] == '\0') continue;
            if (dlopen(names[i], RTLD_NOW | RTLD_GLOBAL)) found = 1;
            else why = dlerror();
        }
        if (!found) {
            snprintf(load_error, sizeof load_error,
                     "CompliantJointPy needs libpython in the host process: none is loaded and it could not be "
                     "opened (%s). Preload the libpython of the Python that built the FMU "
                     "(LD_PRELOAD=%s) or put its folder on LD_LIBRARY_PATH; that Python also needs numpy.",
                     why ? why : "unknown error", PYFMU_LIBPYTHON_PATH[0] ? PYFMU_LIBPYTHON_PATH : "libpython3.x.so");
            return;
        }
    }
    if (!dladdr((void *)&load_inner, &self) || !self.dli_fname ||
        strlen(self.dli_fname) + sizeof PYFMU_INNER + 2 > sizeof path) {
        snprintf(load_error, sizeof load_error, "CompliantJointPy: cannot locate its own binary");
        return;
    }
    strcpy(path, self.dli_fname);
    slash = strrchr(path, '/');
    if (slash) slash[1] = '\0';
    else path[0] = '\0';
    strcat(path, PYFMU_INNER);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        snprintf(load_error, sizeof load_error, "CompliantJointPy: cannot open pythonfmu's library %s: %s", path,
                 dlerror());
        return;
    }
#define LOAD(field, name)                                                                                 \
    do {                                                                                                  \
        *(void **)(&inner.field) = dlsym(lib, name);                                                      \
        if (!inner.field) {                                                                               \
            snprintf(load_error, sizeof load_error, "CompliantJointPy: %s lacks %s", path, name);         \
            return;                                                                                       \
        }                                                                                                 \
    } while (0)
    LOAD(setDebugLogging, "fmi2SetDebugLogging");
    LOAD(instantiate, "fmi2Instantiate");
    LOAD(freeInstance, "fmi2FreeInstance");
    LOAD(setupExperiment, "fmi2SetupExperiment");
    LOAD(enterInitializationMode, "fmi2EnterInitializationMode");
    LOAD(exitInitializationMode, "fmi2ExitInitializationMode");
    LOAD(terminate, "fmi2Terminate");
    LOAD(reset, "fmi2Reset");
    LOAD(getReal, "fmi2GetReal");
    LOAD(getInteger, "fmi2GetInteger");
    LOAD(getBoolean, "fmi2GetBoolean");
    LOAD(getString, "fmi2GetString");
    LOAD(setReal, "fmi2SetReal");
    LOAD(setInteger, "fmi2SetInteger");
    LOAD(setBoolean, "fmi2SetBoolean");
    LOAD(setString, "fmi2SetString");
    LOAD(getFMUstate, "fmi2GetFMUstate");
    LOAD(setFMUstate, "fmi2SetFMUstate");
    LOAD(freeFMUstate, "fmi2FreeFMUstate");
    LOAD(serializedFMUstateSize, "fmi2SerializedFMUstateSize");
    LOAD(serializeFMUstate, "fmi2SerializeFMUstate");
    LOAD(deSerializeFMUstate, "fmi2DeSerializeFMUstate");
    LOAD(getDirectionalDerivative, "fmi2GetDirectionalDerivative");
    LOAD(setRealInputDerivatives, "fmi2SetRealInputDerivatives");
    LOAD(getRealOutputDerivatives, "fmi2GetRealOutputDerivatives");
    LOAD(doStep, "fmi2DoStep");
    LOAD(cancelStep, "fmi2CancelStep");
    LOAD(getStatus, "fmi2GetStatus");
    LOAD(getRealStatus, "fmi2GetRealStatus");
    LOAD(getIntegerStatus, "fmi2GetIntegerStatus");
    LOAD(getBooleanStatus, "fmi2GetBooleanStatus");
    LOAD(getStringStatus, "fmi2GetStringStatus");
#undef LOAD
}

/* ---- one instance ----------------------------------------------------------------------- */
typedef struct {
    fmi2Component inner;
    fmi2CallbackFunctions host; /* the host's callbacks */
    fmi2CallbackFunctions own;  /* pythonfmu's: our logger, this struct as the environment */
    int logging_on;
    size_t n_categories;
    char **categories;
    int recoverable; /* the slave reported a recoverable error during the current call */
} Guard;

static int wanted(const Guard *g, fmi2Status status, fmi2String category) {
    size_t i;
    if (status >= fmi2Warning) return 1;
    if (!g->logging_on) return 0;
    if (g->n_categories == 0) return 1;
    for (i = 0; i < g->n_categories; i++)
        if (category && strcmp(category, g->categories[i]) == 0) return 1;
    return 0;
}

/* pythonfmu passes its message as the format with no arguments: forwarded as the format when it
 * holds no '%' (the same text for any host, also one that prints the format unformatted), else
 * as "%s" with the message as the argument. */
static void guard_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                         fmi2String message, ...) {
    Guard *g = (Guard *)env;
    if (!g || !g->host.logger) return;
    if (status == fmi2Error && category && strcmp(category, PYFMU_RECOVERABLE) == 0) g->recoverable = 1;
    if (status == fmi2Fatal && g->recoverable && message &&
        strncmp(message, PYFMU_FATAL_PREFIX, strlen(PYFMU_FATAL_PREFIX)) == 0)
        return; /* the wrapper of the exception whose reason the slave has just logged */
    if (!wanted(g, status, category)) return;
    if (!message) message = "";
    if (strchr(message, '%'))
        g->host.logger(g->host.componentEnvironment, name, status, category ? category : "logAll", "%s", message);
    else
        g->host.logger(g->host.componentEnvironment, name, status, category ? category : "logAll", message);
}

static fmi2Status mapped(Guard *g, fmi2Status status) {
    if (status == fmi2Fatal && g->recoverable) status = fmi2Error;
    g->recoverable = 0;
    return status;
}

static fmi2Status refused(const char *function) {
    fprintf(stderr, "CompliantJointPy: %s on a NULL instance (did fmi2Instantiate fail?): refused\n", function);
    return fmi2Error;
}

#define GUARD(c)                                 \
    Guard *g = (Guard *)(c);                     \
    if (!g || !g->inner) return refused(__func__); \
    g->recoverable = 0

/* ---- FMI 2.0 ---------------------------------------------------------------------------- */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean loggingOn) {
    Guard *g;
    if (!functions) return NULL;
    pthread_once(&load_once, load_inner);
    if (load_error[0]) {
        fprintf(stderr, "%s\n", load_error); /* hosts without a logger see it too */
        if (functions->logger)
            functions->logger(functions->componentEnvironment, name, fmi2Fatal, "logStatusFatal", "%s", load_error);
        return NULL;
    }
    g = (Guard *)calloc(1, sizeof *g);
    if (!g) return NULL;
    g->host = *functions;
    g->own = *functions;
    g->own.logger = guard_logger;
    g->own.componentEnvironment = g;
    g->logging_on = loggingOn == fmi2True;
    g->inner = inner.instantiate(name, type, guid, resources, &g->own, visible, fmi2True);
    if (!g->inner) {
        free(g);
        return NULL;
    }
    return g;
}

static void drop_categories(Guard *g) {
    size_t i;
    for (i = 0; i < g->n_categories; i++) free(g->categories[i]);
    free(g->categories);
    g->categories = NULL;
    g->n_categories = 0;
}

void fmi2FreeInstance(fmi2Component c) {
    Guard *g = (Guard *)c;
    if (!g) return;
    if (g->inner) inner.freeInstance(g->inner);
    drop_categories(g);
    free(g);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n, const fmi2String categories[]) {
    size_t i;
    GUARD(c);
    drop_categories(g);
    g->logging_on = loggingOn == fmi2True;
    if (g->logging_on && n > 0 && categories) {
        g->categories = (char **)calloc(n, sizeof(char *));
        if (!g->categories) return fmi2Error;
        for (i = 0; i < n; i++) {
            g->categories[i] = strdup(categories[i] ? categories[i] : "");
            if (!g->categories[i]) return fmi2Error;
            g->n_categories = i + 1;
        }
    }
    return mapped(g, inner.setDebugLogging(g->inner, fmi2True, 0, NULL)); /* pythonfmu passes all to us */
}

#define FORWARD(call) \
    GUARD(c);         \
    return mapped(g, call)

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real start, fmi2Boolean stopDef,
                               fmi2Real stop) {
    FORWARD(inner.setupExperiment(g->inner, tolDef, tol, start, stopDef, stop));
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { FORWARD(inner.enterInitializationMode(g->inner)); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { FORWARD(inner.exitInitializationMode(g->inner)); }
fmi2Status fmi2Terminate(fmi2Component c) { FORWARD(inner.terminate(g->inner)); }
fmi2Status fmi2Reset(fmi2Component c) { FORWARD(inner.reset(g->inner)); }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    FORWARD(inner.getReal(g->inner, vr, n, v));
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    FORWARD(inner.getInteger(g->inner, vr, n, v));
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    FORWARD(inner.getBoolean(g->inner, vr, n, v));
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    FORWARD(inner.getString(g->inner, vr, n, v));
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    FORWARD(inner.setReal(g->inner, vr, n, v));
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    FORWARD(inner.setInteger(g->inner, vr, n, v));
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    FORWARD(inner.setBoolean(g->inner, vr, n, v));
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    FORWARD(inner.setString(g->inner, vr, n, v));
}
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { FORWARD(inner.getFMUstate(g->inner, s)); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { FORWARD(inner.setFMUstate(g->inner, s)); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { FORWARD(inner.freeFMUstate(g->inner, s)); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    FORWARD(inner.serializedFMUstateSize(g->inner, s, size));
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte bytes[], size_t size) {
    FORWARD(inner.serializeFMUstate(g->inner, s, bytes, size));
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *s) {
    FORWARD(inner.deSerializeFMUstate(g->inner, bytes, size, s));
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[], fmi2Real dz[]) {
    FORWARD(inner.getDirectionalDerivative(g->inner, u, nu, z, nz, du, dz));
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    FORWARD(inner.setRealInputDerivatives(g->inner, vr, n, order, v));
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    FORWARD(inner.getRealOutputDerivatives(g->inner, vr, n, order, v));
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    FORWARD(inner.doStep(g->inner, t, h, noSetPrior));
}
fmi2Status fmi2CancelStep(fmi2Component c) { FORWARD(inner.cancelStep(g->inner)); }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    FORWARD(inner.getStatus(g->inner, k, v));
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    FORWARD(inner.getRealStatus(g->inner, k, v));
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    FORWARD(inner.getIntegerStatus(g->inner, k, v));
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    FORWARD(inner.getBooleanStatus(g->inner, k, v));
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    FORWARD(inner.getStringStatus(g->inner, k, v));
}
