/* The car's 7-DOF model (Eq. 1-9, Table 1, the conventions of
 * fmu/car/src/model.rs) and its classical RK4, written by hand in C, against
 * the bundled FMU's fmi2DoStep on the same run: 40 s at 100 Hz on the
 * paper's 5 mm, 5 m sine road at 10 m/s, half the front-left spring lost
 * from 20 s, 1 ms substeps, acc_corner1 read after every step.
 *
 * Usage: rk4 <suspension.so> <GUID> <pairs>. Prints each one's time per run
 * (median of the pairs, taken in turn) and the FMU's over the C model's.
 * Built and run by tests/benches/rk4.py. */

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define STATES 14
#define STEPS 4000
#define H 0.01
#define DT 1e-3

/* Table 1 and the paper's road. */
static const double BODY_MASS = 1000.0, ROLL = 550.0, PITCH = 1848.0;
static const double WHEEL_MASS[4] = {25.0, 25.0, 45.0, 45.0};
static const double K[4] = {15000.0, 15000.0, 17000.0, 17000.0};
static const double KN[4] = {15000.0, 15000.0, 17000.0, 17000.0};
static const double BE = 1500.0, BC = 1000.0, KT = 250000.0;
static const double A = 1.2, B = 1.4, C = 0.7, D = 0.8;
static const double AMPLITUDE = 0.005, WAVELENGTH = 5.0, SPEED = 10.0;
static const double FAULT_TIME = 20.0, REDUCTION = 0.5;

/* The road under the four wheels at time t. */
static void road_at(double t, double *road) {
    const double wave = 2.0 * M_PI / WAVELENGTH;
    road[0] = road[1] = AMPLITUDE * sin(wave * (SPEED * t));
    road[2] = road[3] = AMPLITUDE * sin(wave * (SPEED * (t - (A + B) / SPEED)));
}

/* The time derivative of state s (z, theta, phi, y1..y4, then their
 * velocities) on road heights `road`. */
static void rate(const double *s, const double *road, int faulted, double *ds) {
    const double x[4] = {A, A, -B, -B}, l[4] = {-C, D, -C, D};
    double k[4], kn[4];
    memcpy(k, K, sizeof k);
    memcpy(kn, KN, sizeof kn);
    if (faulted) {
        k[0] *= 1.0 - REDUCTION;
        kn[0] *= 1.0 - REDUCTION;
    }
    const double sth = sin(s[1]), cth = cos(s[1]), sph = sin(s[2]), cph = cos(s[2]);
    double heave = 0.0, pitch = 0.0, roll = 0.0;
    for (int i = 0; i < 4; i++) {
        double body = s[0] + x[i] * sth + l[i] * sph;
        double body_rate = s[7] + x[i] * cth * s[8] + l[i] * cph * s[9];
        double d = body - s[3 + i], r = body_rate - s[10 + i];
        double spring = k[i] * d + kn[i] * d * d * d;
        double damper = (r > 0.0 ? BE : BC) * r;
        double on_body = -spring - damper;
        heave += on_body;
        pitch += x[i] * on_body;
        roll += l[i] * on_body;
        double tyre = KT * (s[3 + i] - road[i]);
        ds[10 + i] = (spring + damper - tyre) * (1.0 / WHEEL_MASS[i]);
    }
    memcpy(ds, s + 7, 7 * sizeof(double));
    ds[7] = heave * (1.0 / BODY_MASS);
    ds[8] = cth * pitch * (1.0 / PITCH);
    ds[9] = cph * roll * (1.0 / ROLL);
}

/* acc_corner1: the body's vertical acceleration above the front-left wheel. */
static double acc_corner1(const double *s, double t, int faulted) {
    double ds[STATES], road[4];
    road_at(t, road);
    rate(s, road, faulted, ds);
    double pitch = cos(s[1]) * ds[8] - sin(s[1]) * s[8] * s[8];
    double roll = cos(s[2]) * ds[9] - sin(s[2]) * s[9] * s[9];
    return ds[7] + A * pitch - C * roll;
}

/* The road is computed once per instant, as the FMU does: a substep's
 * end is the next one's start when it is the same number. */
static double native(void) {
    double s[STATES] = {0}, t = 0.0, sum = 0.0, road0[4], road_mid[4], road1[4], road1_t = NAN;
    const double eps = 1e-6 * DT;
    for (int n = 0; n < STEPS; n++) {
        double start = t, end = t + H;
        for (int k = 0; t < end - eps; k++) {
            double grid = start + (k + 1) * DT;
            if (grid > end - eps) grid = end;
            double h = grid - t, k1[STATES], k2[STATES], k3[STATES], k4[STATES], y[STATES];
            int faulted = t >= FAULT_TIME - eps;
            if (t == road1_t)
                memcpy(road0, road1, sizeof road0);
            else
                road_at(t, road0);
            road_at(t + 0.5 * h, road_mid);
            road1_t = t + h;
            road_at(road1_t, road1);
            rate(s, road0, faulted, k1);
            for (int i = 0; i < STATES; i++) y[i] = s[i] + 0.5 * h * k1[i];
            rate(y, road_mid, faulted, k2);
            for (int i = 0; i < STATES; i++) y[i] = s[i] + 0.5 * h * k2[i];
            rate(y, road_mid, faulted, k3);
            for (int i = 0; i < STATES; i++) y[i] = s[i] + h * k3[i];
            rate(y, road1, faulted, k4);
            for (int i = 0; i < STATES; i++)
                s[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            t = grid;
        }
        sum += acc_corner1(s, t, t >= FAULT_TIME - eps);
    }
    return sum;
}

/* The few FMI 2.0 types and functions the run needs (fmi2Functions.h). */
typedef void *Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;
typedef Component (*Instantiate)(const char *, int, const char *, const char *, const Callbacks *,
                                 int, int);
typedef int (*Setup)(Component, int, double, double, int, double);
typedef int (*Call)(Component);
typedef int (*SetReal)(Component, const unsigned *, size_t, const double *);
typedef int (*GetReal)(Component, const unsigned *, size_t, double *);
typedef int (*SetBoolean)(Component, const unsigned *, size_t, const int *);
typedef int (*DoStep)(Component, double, double, int);
typedef void (*Free)(Component);

static struct {
    Instantiate instantiate;
    Setup setup;
    Call enter, exit;
    SetReal set_real;
    GetReal get_real;
    SetBoolean set_boolean;
    DoStep do_step;
    Free free_instance;
    const char *guid;
} fmu;

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "rk4: %s: %s\n", name, dlerror());
        exit(2);
    }
    return f;
}

/* The value references of fault_reduction, start_on_road and acc_corner1
   (suspension.rs). */
#define FAULT_REDUCTION 27u
#define START_ON_ROAD 47u
#define ACC_CORNER1 208u

static double through_fmu(void) {
    Callbacks callbacks = {0};
    Component c = fmu.instantiate("bench", 1, fmu.guid, "", &callbacks, 0, 0);
    const unsigned reduction = FAULT_REDUCTION, on_road = START_ON_ROAD, acc = ACC_CORNER1;
    const double half = REDUCTION;
    /* Dropped onto the road, every state zero, as the C run starts. */
    const int dropped = 0;
    if (!c || fmu.set_real(c, &reduction, 1, &half) || fmu.set_boolean(c, &on_road, 1, &dropped) ||
        fmu.setup(c, 0, 0.0, 0.0, 0, 0.0) ||
        fmu.enter(c) || fmu.exit(c)) {
        fprintf(stderr, "rk4: the FMU did not start\n");
        exit(2);
    }
    double sum = 0.0, value;
    for (int n = 0; n < STEPS; n++) {
        if (fmu.do_step(c, n * H, H, 1) || fmu.get_real(c, &acc, 1, &value)) {
            fprintf(stderr, "rk4: step %d failed\n", n);
            exit(2);
        }
        sum += value;
    }
    fmu.free_instance(c);
    return sum;
}

static double seconds(double (*run)(void), double *result) {
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    *result = run();
    clock_gettime(CLOCK_MONOTONIC, &b);
    return (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: rk4 <suspension.so> <GUID> <pairs>\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "rk4: %s\n", dlerror());
        return 2;
    }
    fmu.instantiate = (Instantiate)symbol(lib, "fmi2Instantiate");
    fmu.setup = (Setup)symbol(lib, "fmi2SetupExperiment");
    fmu.enter = (Call)symbol(lib, "fmi2EnterInitializationMode");
    fmu.exit = (Call)symbol(lib, "fmi2ExitInitializationMode");
    fmu.set_real = (SetReal)symbol(lib, "fmi2SetReal");
    fmu.get_real = (GetReal)symbol(lib, "fmi2GetReal");
    fmu.set_boolean = (SetBoolean)symbol(lib, "fmi2SetBoolean");
    fmu.do_step = (DoStep)symbol(lib, "fmi2DoStep");
    fmu.free_instance = (Free)symbol(lib, "fmi2FreeInstance");
    fmu.guid = argv[2];
    int pairs = atoi(argv[3]);
    if (pairs < 1) pairs = 1;
    double *c_times = calloc(pairs, sizeof(double)), *fmu_times = calloc(pairs, sizeof(double));
    double *ratios = calloc(pairs, sizeof(double)), c_sum = 0.0, fmu_sum = 0.0;
    for (int p = 0; p < pairs; p++) {
        c_times[p] = seconds(native, &c_sum);
        fmu_times[p] = seconds(through_fmu, &fmu_sum);
        ratios[p] = fmu_times[p] / c_times[p];
    }
    qsort(c_times, pairs, sizeof(double), by_value);
    qsort(fmu_times, pairs, sizeof(double), by_value);
    qsort(ratios, pairs, sizeof(double), by_value);
    printf("hand-written C RK4: %.2f ms per 40 s run\n", 1e3 * c_times[pairs / 2]);
    printf("FMU fmi2DoStep:     %.2f ms per 40 s run\n", 1e3 * fmu_times[pairs / 2]);
    printf("FMU / C, median of %d pairs: %.3f (quartiles %.3f-%.3f)\n", pairs, ratios[pairs / 2],
           ratios[pairs / 4], ratios[3 * pairs / 4]);
    printf("sum of acc_corner1: C %.17g, FMU %.17g, relative gap %.1e\n", c_sum, fmu_sum,
           fabs(c_sum - fmu_sum) / fabs(fmu_sum));
    return 0;
}
