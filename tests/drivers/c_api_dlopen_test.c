/* The shared library loaded at run time, as a plugin host, LabVIEW or ctypes loads it: dlopen by
 * path, every entry point found by dlsym under its C name, an observer from the build's certificate
 * run for a second of samples to the same estimates as the library linked statically (this test
 * links wg2_ndo_c too), and a C++ name that must not be exported. The CHECK macro and the failure
 * count are c_api_test.c's: the two are separate programs (one links the library, one loads it).
 *
 *   c_api_dlopen_test LIBRARY CERT   exit code: the number of failed checks */
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drivers/wg2_ndo.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

typedef wg2_ndo_result (*CreateFn)(const char*, const char*, wg2_ndo**, char*, size_t);
typedef wg2_ndo_result (*StepFn)(wg2_ndo*, double, const double*, const double*, const double*,
                                 double*, double*, double*, uint32_t*);
typedef void (*DestroyFn)(wg2_ndo*);
typedef int (*DofFn)(const wg2_ndo*);

int main(int argc, char** argv) {
  void* library;
  CreateFn create;
  StepFn step;
  DestroyFn destroy;
  DofFn dof;
  wg2_ndo *loaded = NULL, *linked = NULL;
  char error[2048];
  int k, differences = 0;
  uint32_t status = 0, linked_status = 0;
  if (argc != 3) {
    fprintf(stderr, "usage: c_api_dlopen_test LIBRARY CERT\n");
    return 1;
  }
  library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (library == NULL) {
    fprintf(stderr, "dlopen %s: %s\n", argv[1], dlerror());
    return 1;
  }
  create = (CreateFn)dlsym(library, "wg2_ndo_create");
  step = (StepFn)dlsym(library, "wg2_ndo_step");
  destroy = (DestroyFn)dlsym(library, "wg2_ndo_destroy");
  dof = (DofFn)dlsym(library, "wg2_ndo_dof");
  CHECK(create != NULL && step != NULL && destroy != NULL && dof != NULL);
  CHECK(dlsym(library, "wg2_ndo_step_many") != NULL && dlsym(library, "wg2_model_load") != NULL &&
        dlsym(library, "wg2_log_read") != NULL);
  /* wg2::InputError's destructor: C++ stays inside the library. */
  CHECK(dlsym(library, "_ZN3wg210InputErrorD1Ev") == NULL);
  if (create == NULL || step == NULL || destroy == NULL || dof == NULL) return 1;

  CHECK(create(NULL, "/nonexistent/gains.json", &loaded, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(loaded == NULL && strstr(error, "/nonexistent/gains.json") != NULL);
  CHECK(create(NULL, argv[2], &loaded, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_ndo_create(NULL, argv[2], &linked, error, sizeof error) == WG2_NDO_OK);
  if (loaded == NULL || linked == NULL) return 1;
  CHECK(dof(loaded) == 2);
  for (k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const double q[2] = {0.4 * sin(t), -0.2 * cos(2 * t)};
    const double dq[2] = {0.4 * cos(t), 0.4 * sin(2 * t)};
    const double tau[2] = {0.1, 0.02};
    double a[2], b[2];
    step(loaded, t, q, dq, tau, NULL, NULL, a, &status);
    wg2_ndo_step(linked, t, q, dq, tau, NULL, NULL, b, &linked_status);
    if (memcmp(a, b, sizeof a) != 0 || status != linked_status) ++differences;
  }
  CHECK(differences == 0);
  CHECK(status == WG2_NDO_STATUS_OK);
  destroy(loaded);
  wg2_ndo_destroy(linked);
  CHECK(dlclose(library) == 0);
  if (failures == 0) printf("c_api_dlopen_test: all checks passed\n");
  return failures;
}
