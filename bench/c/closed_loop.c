/* The yardstick of BENCHMARKS.md, "The campaign worker against a minimal C host": the paper's
 * closed loop (Gauss-Seidel, controller first: docs/ARCHITECTURE.md) over the plant's and the
 * controller's FMI 2.0 C ABI, with nothing else: dlopen the two shared libraries, instantiate,
 * initialize, then per communication step one fmi2GetReal of the plant's outputs, one
 * fmi2SetReal of the controller's measurement, one fmi2GetReal of its outputs, one fmi2SetReal
 * of the plant's tau and two fmi2DoStep, all on fixed arrays. It prints the time per step of
 * the stepping loop (the instances made and initialized before the clock starts), and the
 * tracking error e at the end, so a run that went wrong shows.
 *
 * Every value reference and count comes from the command line: the driver
 * (bench/src/bin/worker_vs_c.rs) passes those of `uuv_fmu_vr`, the one place they live.
 *
 *   closed_loop PLANT.so PLANT_GUID CONTROLLER.so CONTROLLER_GUID STEPS H REPEATS \
 *               PLANT_OUT N_PLANT_OUT PLANT_TAU CTRL_MEAS CTRL_OUT N_CTRL_OUT CTRL_E
 *
 * PLANT_OUT..+N_PLANT_OUT: the plant outputs read (eta, eta_dot, eta_ddot first, 15 values,
 * then the rest the Rust master reads); CTRL_MEAS..+15: the controller's eta, eta_dot, eta_ddot;
 * CTRL_OUT..+N_CTRL_OUT: the controller outputs read (tau first); PLANT_TAU..+5; CTRL_E: the
 * first of the controller's e[1..5]. Output: one line per repeat, "ns_per_step <x>", then
 * "e <e1> ... <e5>".
 */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* The few FMI 2.0 types this host needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef int fmi2Status; /* fmi2OK = 0 */
enum { fmi2CoSimulation = 1 };
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, int, fmi2String, fmi2String,
                                      const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                      fmi2Real);
typedef fmi2Status (*Mode)(fmi2Component);
typedef fmi2Status (*Reals)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetReals)(fmi2Component, const fmi2ValueReference *, size_t,
                               const fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);

typedef struct {
    fmi2Component c;
    Reals get;
    SetReals set;
    DoStep step;
    FreeInstance free_instance;
} Slave;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env;
    fprintf(stderr, "%s [%s] status %d: ", name, category, status);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static void die(const char *what) {
    fprintf(stderr, "closed_loop: %s\n", what);
    exit(1);
}

static void *sym(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) die(name);
    return f;
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static Slave open_slave(const char *path, const char *guid, const char *name) {
    Slave s;
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) die(dlerror());
    Instantiate inst = (Instantiate)sym(lib, "fmi2Instantiate");
    SetupExperiment setup = (SetupExperiment)sym(lib, "fmi2SetupExperiment");
    Mode enter = (Mode)sym(lib, "fmi2EnterInitializationMode");
    Mode exit_init = (Mode)sym(lib, "fmi2ExitInitializationMode");
    s.get = (Reals)sym(lib, "fmi2GetReal");
    s.set = (SetReals)sym(lib, "fmi2SetReal");
    s.step = (DoStep)sym(lib, "fmi2DoStep");
    s.free_instance = (FreeInstance)sym(lib, "fmi2FreeInstance");
    s.c = inst(name, fmi2CoSimulation, guid, NULL, &callbacks, 0, 0);
    if (!s.c) die("fmi2Instantiate returned NULL");
    if (setup(s.c, 0, 0.0, 0.0, 0, 0.0) || enter(s.c) || exit_init(s.c)) die("initialization");
    return s;
}

static void run_of(fmi2ValueReference *vr, unsigned first, int n) {
    for (int i = 0; i < n; i++) vr[i] = first + (unsigned)i;
}

int main(int argc, char **argv) {
    if (argc != 15) die("usage: see the header of bench/c/closed_loop.c");
    long steps = atol(argv[5]);
    double h = atof(argv[6]);
    int repeats = atoi(argv[7]);
    int n_plant_out = atoi(argv[9]), n_ctrl_out = atoi(argv[13]);
    if (n_plant_out < 15 || n_plant_out > 64 || n_ctrl_out < 5 || n_ctrl_out > 64) die("counts");
    fmi2ValueReference plant_out[64], plant_tau[5], ctrl_meas[15], ctrl_out[64], ctrl_e[5];
    run_of(plant_out, (unsigned)atoi(argv[8]), n_plant_out);
    run_of(plant_tau, (unsigned)atoi(argv[10]), 5);
    run_of(ctrl_meas, (unsigned)atoi(argv[11]), 15);
    run_of(ctrl_out, (unsigned)atoi(argv[12]), n_ctrl_out);
    run_of(ctrl_e, (unsigned)atoi(argv[14]), 5);
    fmi2Real p[64], c[64], e[5];
    for (int r = 0; r < repeats; r++) {
        Slave plant = open_slave(argv[1], argv[2], "plant");
        Slave ctrl = open_slave(argv[3], argv[4], "controller");
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (long k = 0; k < steps; k++) {
            double t = (double)k * h;
            if (plant.get(plant.c, plant_out, (size_t)n_plant_out, p) ||
                ctrl.set(ctrl.c, ctrl_meas, 15, p) ||
                ctrl.get(ctrl.c, ctrl_out, (size_t)n_ctrl_out, c) ||
                plant.set(plant.c, plant_tau, 5, c) || plant.step(plant.c, t, h, 1) ||
                ctrl.step(ctrl.c, t, h, 1))
                die("a call of the loop failed");
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double ns = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
        printf("ns_per_step %.3f\n", ns / (double)steps);
        if (ctrl.get(ctrl.c, ctrl_e, 5, e)) die("fmi2GetReal(e)");
        plant.free_instance(plant.c);
        ctrl.free_instance(ctrl.c);
    }
    printf("e %.17g %.17g %.17g %.17g %.17g\n", e[0], e[1], e[2], e[3], e[4]);
    return 0;
}
