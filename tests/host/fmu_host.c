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

static void fmi2_events(fmi2Component c);

/* One communication step of 0.01 s from step i. */
static void fmi2_advance(fmi2Component c, int i) {
    double t = i * 0.01;
    if (!exchange) {
        CHECK(FN(fmi2, DoStep)(c, t, 0.01, fmi2True), "fmi2DoStep failed");
        return;
    }
    double x[MAX_STATES], dx[MAX_STATES];
    for (int k = 0; k < SUBSTEPS; k++) {
        double tk = t + k * 0.001;
        CHECK(FN(fmi2, SetTime)(c, tk), "fmi2SetTime failed");
        CHECK(FN(fmi2, GetContinuousStates)(c, x, (size_t)states), "fmi2GetContinuousStates failed");
        CHECK(FN(fmi2, GetDerivatives)(c, dx, (size_t)states), "fmi2GetDerivatives failed");
        for (int j = 0; j < states; j++) x[j] += 0.001 * dx[j];
        CHECK(FN(fmi2, SetTime)(c, t + (k + 1) * 0.001), "fmi2SetTime failed");
        CHECK(FN(fmi2, SetContinuousStates)(c, x, (size_t)states), "fmi2SetContinuousStates failed");
        fmi2Boolean event = fmi2False, stop = fmi2False;
        CHECK(FN(fmi2, CompletedIntegratorStep)(c, fmi2True, &event, &stop), "fmi2CompletedIntegratorStep failed");
        if (event || (timed && t + (k + 1) * 0.001 >= next_event - 1e-12)) {
            CHECK(FN(fmi2, EnterEventMode)(c), "fmi2EnterEventMode failed");
            fmi2_events(c);
        }
    }
}

static void fmi2_outputs(fmi2Component c, double *values) {
    CHECK(FN(fmi2, GetReal)(c, out_vr, (size_t)n_out, values), "fmi2GetReal failed");
}

/* The event iteration, then back to continuous time. */
static void fmi2_events(fmi2Component c) {
    fmi2EventInfo info;
    memset(&info, 0, sizeof info);
    info.newDiscreteStatesNeeded = fmi2True;
    while (info.newDiscreteStatesNeeded)
        CHECK(FN(fmi2, NewDiscreteStates)(c, &info), "fmi2NewDiscreteStates failed");
    timed = info.nextEventTimeDefined;
    next_event = info.nextEventTime;
    CHECK(FN(fmi2, EnterContinuousTimeMode)(c), "fmi2EnterContinuousTimeMode failed");
}

static fmi2Component fmi2_start(const char *token) {
    fmi2Type type = exchange ? fmi2ModelExchange : fmi2CoSimulation;
    fmi2Component c = FN(fmi2, Instantiate)("host", type, token, "file:///", &fmi2_callbacks, fmi2False, fmi2False);
    if (!c) fail("fmi2Instantiate failed");
    CHECK(FN(fmi2, SetReal)(c, set_vr, (size_t)n_set, set_value), "fmi2SetReal failed");
    CHECK(FN(fmi2, SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment failed");
    CHECK(FN(fmi2, EnterInitializationMode)(c), "fmi2EnterInitializationMode failed");
    CHECK(FN(fmi2, ExitInitializationMode)(c), "fmi2ExitInitializationMode failed");
    if (exchange) fmi2_events(c);
    return c;
}

/* The serialized state at 20 s, and its size. */
static fmi2Byte *fmi2_save(fmi2Component c, size_t *size) {
    fmi2FMUstate state = NULL;
    CHECK(FN(fmi2, GetFMUstate)(c, &state), "fmi2GetFMUstate failed");
    CHECK(FN(fmi2, SerializedFMUstateSize)(c, state, size), "fmi2SerializedFMUstateSize failed");
    fmi2Byte *bytes = malloc(*size);
    CHECK(FN(fmi2, SerializeFMUstate)(c, state, bytes, *size), "fmi2SerializeFMUstate failed");
    CHECK(FN(fmi2, FreeFMUstate)(c, &state), "fmi2FreeFMUstate failed");
    return bytes;
}

static void fmi2_restore(fmi2Component c, const fmi2Byte *bytes, size_t size) {
    fmi2FMUstate state = NULL;
    CHECK(FN(fmi2, DeSerializeFMUstate)(c, bytes, size, &state), "fmi2DeSerializeFMUstate failed");
    CHECK(FN(fmi2, SetFMUstate)(c, state), "fmi2SetFMUstate failed");
    CHECK(FN(fmi2, FreeFMUstate)(c, &state), "fmi2FreeFMUstate failed");
}

static void run_fmi2(const char *token) {
    fmi2Component c = fmi2_start(token);
    double values[MAX_VARS];
    fmi2Byte *saved = NULL;
    size_t size = 0;
    header();
    for (int i = 0; i < STEPS; i++) {
        if (i == SAVE_AT) saved = fmi2_save(c, &size);
        fmi2_outputs(c, values);
        print_row(i * 0.01, values);
        fmi2_advance(c, i);
    }
    fmi2_outputs(c, end_first);
    print_row(STEPS * 0.01, end_first);
    fmi2_restore(c, saved, size);
    for (int i = SAVE_AT; i < STEPS; i++) fmi2_advance(c, i);
    fmi2_outputs(c, end_again);
    same_end();
    refused(FN(fmi2, SetReal)(c, set_vr, 1, set_value));
    FN(fmi2, FreeInstance)(c);
    free(saved);
}

/* ---------------------------------------------------------------- FMI 3.0 */

static void fmi3_log(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env, (void)category;
    note_error((int)status, message);
}

static void fmi3_events(fmi3Instance s);

static void fmi3_advance(fmi3Instance s, int i) {
    double t = i * 0.01;
    fmi3Boolean event = fmi3False, stop = fmi3False, early = fmi3False;
    if (!exchange) {
        double last = 0.0;
        CHECK(FN(fmi3, DoStep)(s, t, 0.01, fmi3True, &event, &stop, &early, &last), "fmi3DoStep failed");
        return;
    }
    double x[MAX_STATES], dx[MAX_STATES];
    for (int k = 0; k < SUBSTEPS; k++) {
        CHECK(FN(fmi3, SetTime)(s, t + k * 0.001), "fmi3SetTime failed");
        CHECK(FN(fmi3, GetContinuousStates)(s, x, (size_t)states), "fmi3GetContinuousStates failed");
        CHECK(FN(fmi3, GetContinuousStateDerivatives)(s, dx, (size_t)states), "fmi3GetContinuousStateDerivatives failed");
        for (int j = 0; j < states; j++) x[j] += 0.001 * dx[j];
        CHECK(FN(fmi3, SetTime)(s, t + (k + 1) * 0.001), "fmi3SetTime failed");
        CHECK(FN(fmi3, SetContinuousStates)(s, x, (size_t)states), "fmi3SetContinuousStates failed");
        CHECK(FN(fmi3, CompletedIntegratorStep)(s, fmi3True, &event, &stop), "fmi3CompletedIntegratorStep failed");
        if (event || (timed && t + (k + 1) * 0.001 >= next_event - 1e-12)) {
            CHECK(FN(fmi3, EnterEventMode)(s), "fmi3EnterEventMode failed");
            fmi3_events(s);
        }
    }
}

static void fmi3_outputs(fmi3Instance s, double *values) {
    CHECK(FN(fmi3, GetFloat64)(s, out_vr, (size_t)n_out, values, (size_t)n_out), "fmi3GetFloat64 failed");
}

/* The event iteration, then back to continuous time. */
static void fmi3_events(fmi3Instance s) {
    fmi3Boolean again = fmi3True, stop, nominals, values, defined = fmi3False;
    double next = 0.0;
    while (again)
        CHECK(FN(fmi3, UpdateDiscreteStates)(s, &again, &stop, &nominals, &values, &defined, &next),
              "fmi3UpdateDiscreteStates failed");
    timed = defined;
    next_event = next;
    CHECK(FN(fmi3, EnterContinuousTimeMode)(s), "fmi3EnterContinuousTimeMode failed");
}

static fmi3Instance fmi3_start(const char *token) {
    fmi3Instance s = exchange
        ? FN(fmi3, InstantiateModelExchange)("host", token, NULL, fmi3False, fmi3False, NULL, fmi3_log)
        : FN(fmi3, InstantiateCoSimulation)("host", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                             NULL, 0, NULL, fmi3_log, NULL);
    if (!s) fail("fmi3Instantiate failed");
    CHECK(FN(fmi3, SetFloat64)(s, set_vr, (size_t)n_set, set_value, (size_t)n_set), "fmi3SetFloat64 failed");
    CHECK(FN(fmi3, EnterInitializationMode)(s, fmi3False, 0.0, 0.0, fmi3False, 0.0),
          "fmi3EnterInitializationMode failed");
    CHECK(FN(fmi3, ExitInitializationMode)(s), "fmi3ExitInitializationMode failed");
    if (exchange) fmi3_events(s);
    return s;
}

static fmi3Byte *fmi3_save(fmi3Instance s, size_t *size) {
    fmi3FMUState state = NULL;
    CHECK(FN(fmi3, GetFMUState)(s, &state), "fmi3GetFMUState failed");
    CHECK(FN(fmi3, SerializedFMUStateSize)(s, state, size), "fmi3SerializedFMUStateSize failed");
    fmi3Byte *bytes = malloc(*size);
    CHECK(FN(fmi3, SerializeFMUState)(s, state, bytes, *size), "fmi3SerializeFMUState failed");
    CHECK(FN(fmi3, FreeFMUState)(s, &state), "fmi3FreeFMUState failed");
    return bytes;
}

static void fmi3_restore(fmi3Instance s, const fmi3Byte *bytes, size_t size) {
    fmi3FMUState state = NULL;
    CHECK(FN(fmi3, DeserializeFMUState)(s, bytes, size, &state), "fmi3DeserializeFMUState failed");
    CHECK(FN(fmi3, SetFMUState)(s, state), "fmi3SetFMUState failed");
    CHECK(FN(fmi3, FreeFMUState)(s, &state), "fmi3FreeFMUState failed");
}

static void run_fmi3(const char *token) {
    fmi3Instance s = fmi3_start(token);
    double values[MAX_VARS];
    fmi3Byte *saved = NULL;
    size_t size = 0;
    header();
    for (int i = 0; i < STEPS; i++) {
        if (i == SAVE_AT) saved = fmi3_save(s, &size);
        fmi3_outputs(s, values);
        print_row(i * 0.01, values);
        fmi3_advance(s, i);
    }
    fmi3_outputs(s, end_first);
    print_row(STEPS * 0.01, end_first);
    fmi3_restore(s, saved, size);
    for (int i = SAVE_AT; i < STEPS; i++) fmi3_advance(s, i);
    fmi3_outputs(s, end_again);
    same_end();
    refused(FN(fmi3, SetFloat64)(s, set_vr, 1, set_value, 1));
    FN(fmi3, FreeInstance)(s);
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
    if (!strcmp(argv[2], "2")) run_fmi2(argv[4]);
    else run_fmi3(argv[4]);
    return 0;
}
