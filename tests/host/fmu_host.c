/* A small FMU host, built for each platform an FMU carries (gcc for Linux
 * x86-64, mingw-w64 for Windows, the aarch64 gcc for Linux ARM64), so that
 * each platform's library runs on that platform's code (natively, under
 * wine, under qemu-aarch64).
 *
 *   fmu_host LIBRARY 2|3 cs|me TOKEN STATES [--set VR=VALUE]... [--out VR]...
 *
 * It runs 40 s from 0 (communication step 0.01 s; Model Exchange by
 * explicit Euler at 1 ms) and prints the outputs at every 0.01 s as CSV.
 * At 20 s it saves the state and serializes it; at the end it deserializes
 * and restores it, runs 20-40 s again and checks that the end is the same
 * bit for bit. Last, it sets the first --set variable, a fixed parameter,
 * again and checks that the FMU refuses it with an error and a log message.
 * Any failure exits non-zero with one line on stderr. */

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
#endif

#define MAX_VARS 64
#define STEPS 4000      /* 40 s of 0.01 s */
#define SAVE_AT 2000    /* 20 s */
#define SUBSTEPS 10     /* Model Exchange: 1 ms Euler steps */
#define MAX_STATES 64

static void *lib;
static void *instance;
static unsigned set_vr[MAX_VARS], out_vr[MAX_VARS];
static double set_value[MAX_VARS], end_first[MAX_VARS], end_again[MAX_VARS];
static int n_set, n_out, exchange, states;
static int errors_logged;
/* Model Exchange: the next time event, if the FMU named one. */
static int timed;
static double next_event;
static char last_error[512];

static void fail(const char *what) {
    fprintf(stderr, "fmu_host: %s\n", what);
    exit(1);
}

static void *need(const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        static char line[128];
        snprintf(line, sizeof line, "the library has no %s", name);
        fail(line);
    }
    return f;
}

#define FN(prefix, name) ((prefix##name##TYPE *)need(#prefix #name))
#define CHECK(call, what) do { if ((call) > 1) fail(what); } while (0)

static void note_error(int status, const char *message) {
    if (status >= 3) { /* fmi2Error, fmi3Error and worse */
        errors_logged++;
        snprintf(last_error, sizeof last_error, "%s", message);
    }
}

/* One CSV row: the time and every output. */
static void print_row(double t, const double *values) {
    printf("%.17g", t);
    for (int i = 0; i < n_out; i++) printf(",%.17g", values[i]);
    printf("\n");
}

static void parse(int argc, char **argv) {
    for (int i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--set") && i + 1 < argc && n_set < MAX_VARS) {
            if (sscanf(argv[++i], "%u=%lf", &set_vr[n_set], &set_value[n_set]) != 2) fail("--set VR=VALUE");
            n_set++;
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc && n_out < MAX_VARS) {
            out_vr[n_out++] = (unsigned)strtoul(argv[++i], NULL, 10);
        } else {
            fail("usage: fmu_host LIBRARY 2|3 cs|me TOKEN STATES [--set VR=VALUE]... [--out VR]...");
        }
    }
    if (n_set == 0 || n_out == 0) fail("give at least one --set and one --out");
}

static void header(void) {
    printf("time");
    for (int i = 0; i < n_out; i++) printf(",%u", out_vr[i]);
    printf("\n");
}

static void same_end(void) {
    if (memcmp(end_first, end_again, sizeof(double) * (size_t)n_out) != 0)
        fail("the run from the restored state ends elsewhere than the first run");
    fprintf(stderr, "fmu_host: the restored state runs to the same end, bit for bit\n");
}

static void refused(int status) {
    if (status != 3 || errors_logged == 0) fail("setting a fixed parameter after initialization was not refused");
    fprintf(stderr, "fmu_host: refused with an error: %s\n", last_error);
}

/* The calls a run makes, each FMI version's own. The run, the Model
 * Exchange steps and the state check are written once, over them. */
typedef struct {
    void (*start)(const char *token);
    void (*do_step)(double t);                 /* Co-Simulation: 0.01 s from t */
    void (*set_time)(double t);
    void (*get_states)(double *x);
    void (*get_derivatives)(double *dx);
    void (*set_states)(const double *x);
    int (*completed)(void);                    /* 1 if the FMU asks for event mode */
    void (*event_mode)(void);                  /* enter it and iterate */
    void (*outputs)(double *values);
    void *(*save)(size_t *size);               /* the serialized state */
    void (*restore)(const void *bytes, size_t size);
    int (*set_again)(void);                    /* the first --set once more */
    void (*free_instance)(void);
} Api;

/* ---------------------------------------------------------------- FMI 2.0 */

static void fmi2_log(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                     fmi2String message, ...) {
    char text[512];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    (void)env, (void)name, (void)category;
    note_error((int)status, text);
}

static fmi2CallbackFunctions fmi2_callbacks = {fmi2_log, calloc, free, NULL, NULL};

static void fmi2_do_step(double t) {
    CHECK(FN(fmi2, DoStep)(instance, t, 0.01, fmi2True), "fmi2DoStep failed");
}

static void fmi2_set_time(double t) { CHECK(FN(fmi2, SetTime)(instance, t), "fmi2SetTime failed"); }

static void fmi2_get_states(double *x) {
    CHECK(FN(fmi2, GetContinuousStates)(instance, x, (size_t)states), "fmi2GetContinuousStates failed");
}

static void fmi2_get_derivatives(double *dx) {
    CHECK(FN(fmi2, GetDerivatives)(instance, dx, (size_t)states), "fmi2GetDerivatives failed");
}

static void fmi2_set_states(const double *x) {
    CHECK(FN(fmi2, SetContinuousStates)(instance, x, (size_t)states), "fmi2SetContinuousStates failed");
}

static int fmi2_completed(void) {
    fmi2Boolean event = fmi2False, stop = fmi2False;
    CHECK(FN(fmi2, CompletedIntegratorStep)(instance, fmi2True, &event, &stop), "fmi2CompletedIntegratorStep failed");
    return event;
}

/* The event iteration, then back to continuous time. */
static void fmi2_iterate(void) {
    fmi2EventInfo info;
    memset(&info, 0, sizeof info);
    info.newDiscreteStatesNeeded = fmi2True;
    while (info.newDiscreteStatesNeeded)
        CHECK(FN(fmi2, NewDiscreteStates)(instance, &info), "fmi2NewDiscreteStates failed");
    timed = info.nextEventTimeDefined;
    next_event = info.nextEventTime;
    CHECK(FN(fmi2, EnterContinuousTimeMode)(instance), "fmi2EnterContinuousTimeMode failed");
}

static void fmi2_event_mode(void) {
    CHECK(FN(fmi2, EnterEventMode)(instance), "fmi2EnterEventMode failed");
    fmi2_iterate();
}

static void fmi2_outputs(double *values) {
    CHECK(FN(fmi2, GetReal)(instance, out_vr, (size_t)n_out, values), "fmi2GetReal failed");
}

static void fmi2_start(const char *token) {
    fmi2Type type = exchange ? fmi2ModelExchange : fmi2CoSimulation;
    instance = FN(fmi2, Instantiate)("host", type, token, "file:///", &fmi2_callbacks, fmi2False, fmi2False);
    if (!instance) fail("fmi2Instantiate failed");
    CHECK(FN(fmi2, SetReal)(instance, set_vr, (size_t)n_set, set_value), "fmi2SetReal failed");
    CHECK(FN(fmi2, SetupExperiment)(instance, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment failed");
    CHECK(FN(fmi2, EnterInitializationMode)(instance), "fmi2EnterInitializationMode failed");
    CHECK(FN(fmi2, ExitInitializationMode)(instance), "fmi2ExitInitializationMode failed");
    if (exchange) fmi2_iterate();
}

static void *fmi2_save(size_t *size) {
    fmi2FMUstate state = NULL;
    CHECK(FN(fmi2, GetFMUstate)(instance, &state), "fmi2GetFMUstate failed");
    CHECK(FN(fmi2, SerializedFMUstateSize)(instance, state, size), "fmi2SerializedFMUstateSize failed");
    fmi2Byte *bytes = malloc(*size);
    CHECK(FN(fmi2, SerializeFMUstate)(instance, state, bytes, *size), "fmi2SerializeFMUstate failed");
    CHECK(FN(fmi2, FreeFMUstate)(instance, &state), "fmi2FreeFMUstate failed");
    return bytes;
}

static void fmi2_restore(const void *bytes, size_t size) {
    fmi2FMUstate state = NULL;
    CHECK(FN(fmi2, DeSerializeFMUstate)(instance, bytes, size, &state), "fmi2DeSerializeFMUstate failed");
    CHECK(FN(fmi2, SetFMUstate)(instance, state), "fmi2SetFMUstate failed");
    CHECK(FN(fmi2, FreeFMUstate)(instance, &state), "fmi2FreeFMUstate failed");
}

static int fmi2_set_again(void) { return FN(fmi2, SetReal)(instance, set_vr, 1, set_value); }

static void fmi2_free(void) { FN(fmi2, FreeInstance)(instance); }

static const Api FMI2 = {fmi2_start,     fmi2_do_step, fmi2_set_time,   fmi2_get_states, fmi2_get_derivatives,
                         fmi2_set_states, fmi2_completed, fmi2_event_mode, fmi2_outputs,   fmi2_save,
                         fmi2_restore,    fmi2_set_again, fmi2_free};

/* ---------------------------------------------------------------- FMI 3.0 */

static void fmi3_log(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env, (void)category;
    note_error((int)status, message);
}

static void fmi3_do_step(double t) {
    fmi3Boolean event = fmi3False, stop = fmi3False, early = fmi3False;
    double last = 0.0;
    CHECK(FN(fmi3, DoStep)(instance, t, 0.01, fmi3True, &event, &stop, &early, &last), "fmi3DoStep failed");
}

static void fmi3_set_time(double t) { CHECK(FN(fmi3, SetTime)(instance, t), "fmi3SetTime failed"); }

static void fmi3_get_states(double *x) {
    CHECK(FN(fmi3, GetContinuousStates)(instance, x, (size_t)states), "fmi3GetContinuousStates failed");
}

static void fmi3_get_derivatives(double *dx) {
    CHECK(FN(fmi3, GetContinuousStateDerivatives)(instance, dx, (size_t)states),
          "fmi3GetContinuousStateDerivatives failed");
}

static void fmi3_set_states(const double *x) {
    CHECK(FN(fmi3, SetContinuousStates)(instance, x, (size_t)states), "fmi3SetContinuousStates failed");
}

static int fmi3_completed(void) {
    fmi3Boolean event = fmi3False, stop = fmi3False;
    CHECK(FN(fmi3, CompletedIntegratorStep)(instance, fmi3True, &event, &stop), "fmi3CompletedIntegratorStep failed");
    return event;
}

/* The event iteration, then back to continuous time. */
static void fmi3_iterate(void) {
    fmi3Boolean again = fmi3True, stop, nominals, values, defined = fmi3False;
    double next = 0.0;
    while (again)
        CHECK(FN(fmi3, UpdateDiscreteStates)(instance, &again, &stop, &nominals, &values, &defined, &next),
              "fmi3UpdateDiscreteStates failed");
    timed = defined;
    next_event = next;
    CHECK(FN(fmi3, EnterContinuousTimeMode)(instance), "fmi3EnterContinuousTimeMode failed");
}

static void fmi3_event_mode(void) {
    CHECK(FN(fmi3, EnterEventMode)(instance), "fmi3EnterEventMode failed");
    fmi3_iterate();
}

static void fmi3_outputs(double *values) {
    CHECK(FN(fmi3, GetFloat64)(instance, out_vr, (size_t)n_out, values, (size_t)n_out), "fmi3GetFloat64 failed");
}

static void fmi3_start(const char *token) {
    instance = exchange
        ? FN(fmi3, InstantiateModelExchange)("host", token, NULL, fmi3False, fmi3False, NULL, fmi3_log)
        : FN(fmi3, InstantiateCoSimulation)("host", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                             NULL, 0, NULL, fmi3_log, NULL);
    if (!instance) fail("fmi3Instantiate failed");
    CHECK(FN(fmi3, SetFloat64)(instance, set_vr, (size_t)n_set, set_value, (size_t)n_set), "fmi3SetFloat64 failed");
    CHECK(FN(fmi3, EnterInitializationMode)(instance, fmi3False, 0.0, 0.0, fmi3False, 0.0),
          "fmi3EnterInitializationMode failed");
    CHECK(FN(fmi3, ExitInitializationMode)(instance), "fmi3ExitInitializationMode failed");
    if (exchange) fmi3_iterate();
}

static void *fmi3_save(size_t *size) {
    fmi3FMUState state = NULL;
    CHECK(FN(fmi3, GetFMUState)(instance, &state), "fmi3GetFMUState failed");
    CHECK(FN(fmi3, SerializedFMUStateSize)(instance, state, size), "fmi3SerializedFMUStateSize failed");
    fmi3Byte *bytes = malloc(*size);
    CHECK(FN(fmi3, SerializeFMUState)(instance, state, bytes, *size), "fmi3SerializeFMUState failed");
    CHECK(FN(fmi3, FreeFMUState)(instance, &state), "fmi3FreeFMUState failed");
    return bytes;
}

static void fmi3_restore(const void *bytes, size_t size) {
    fmi3FMUState state = NULL;
    CHECK(FN(fmi3, DeserializeFMUState)(instance, bytes, size, &state), "fmi3DeserializeFMUState failed");
    CHECK(FN(fmi3, SetFMUState)(instance, state), "fmi3SetFMUState failed");
    CHECK(FN(fmi3, FreeFMUState)(instance, &state), "fmi3FreeFMUState failed");
}

static int fmi3_set_again(void) { return FN(fmi3, SetFloat64)(instance, set_vr, 1, set_value, 1); }

static void fmi3_free(void) { FN(fmi3, FreeInstance)(instance); }

static const Api FMI3 = {fmi3_start,     fmi3_do_step, fmi3_set_time,   fmi3_get_states, fmi3_get_derivatives,
                         fmi3_set_states, fmi3_completed, fmi3_event_mode, fmi3_outputs,   fmi3_save,
                         fmi3_restore,    fmi3_set_again, fmi3_free};

/* ------------------------------------------------------- the run, once */

/* One communication step of 0.01 s from step i: the FMU's own, or
 * explicit Euler steps of 1 ms with the events the FMU asks for and its
 * time events. */
static void advance(const Api *api, int i) {
    double t = i * 0.01;
    if (!exchange) {
        api->do_step(t);
        return;
    }
    double x[MAX_STATES], dx[MAX_STATES];
    for (int k = 0; k < SUBSTEPS; k++) {
        double next = t + (k + 1) * 0.001;
        api->set_time(t + k * 0.001);
        api->get_states(x);
        api->get_derivatives(dx);
        for (int j = 0; j < states; j++) x[j] += 0.001 * dx[j];
        api->set_time(next);
        api->set_states(x);
        if (api->completed() || (timed && next >= next_event - 1e-12)) api->event_mode();
    }
}

static void run(const Api *api, const char *token) {
    double values[MAX_VARS];
    void *saved = NULL;
    size_t size = 0;
    api->start(token);
    header();
    for (int i = 0; i < STEPS; i++) {
        if (i == SAVE_AT) saved = api->save(&size);
        api->outputs(values);
        print_row(i * 0.01, values);
        advance(api, i);
    }
    api->outputs(end_first);
    print_row(STEPS * 0.01, end_first);
    api->restore(saved, size);
    for (int i = SAVE_AT; i < STEPS; i++) advance(api, i);
    api->outputs(end_again);
    same_end();
    refused(api->set_again());
    api->free_instance();
    free(saved);
}

int main(int argc, char **argv) {
    if (argc < 6) fail("usage: fmu_host LIBRARY 2|3 cs|me TOKEN STATES [--set VR=VALUE]... [--out VR]...");
    lib = open_library(argv[1]);
    if (!lib) fail("cannot load the library");
    exchange = !strcmp(argv[3], "me");
    states = atoi(argv[5]);
    if (states < 0 || states > MAX_STATES) fail("STATES must be 0-64");
    parse(argc, argv);
    run(!strcmp(argv[2], "2") ? &FMI2 : &FMI3, argv[4]);
    return 0;
}
