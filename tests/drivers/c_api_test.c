/* The C interface (drivers/wg2_ndo.h), used from C as an S-function or a ctypes caller would:
 * creation from the certificate file and from the generated header (wg2-design-gains --emit-header,
 * made at build time), the closed form of a robot at rest, fault bits with held outputs, reset,
 * argument errors, and the refusal of unreadable and of tampered certificates, with messages; the
 * batch step, logs from arrays with their checks, friction options, and the model's dynamics.
 * Plain C99 with its own CHECK macro; the exit code is the number of failed checks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drivers/wg2_ndo.h"
#include "wg2_gains.h" /* generated at build time next to WG2_TEST_GAINS_JSON */

static int failures = 0;
#define CHECK(cond)                                                        \
  do {                                                                     \
    if (!(cond)) {                                                         \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                          \
    }                                                                      \
  } while (0)

/* Backward Euler contracts at the certificate's decay rate (alpha ~ 17 1/s for these gains):
 * after 3 s at rest the error is below exp(-50) of its start. */
#define REST_STEPS 3000
#define REST_TOLERANCE 1e-9
static const double kH = 1e-3;

/* Runs REST_STEPS samples at rest (dq = 0) under a constant motor torque; returns the last status. */
static unsigned RunAtRest(wg2_ndo* ndo, const double q[2], const double tau[2], double tau_int_hat[2]) {
  const double dq[2] = {0.0, 0.0};
  uint32_t status = 0;
  int k;
  for (k = 0; k < REST_STEPS; ++k) {
    CHECK(wg2_ndo_step(ndo, k * kH, q, dq, tau, NULL, NULL, tau_int_hat, &status) == WG2_NDO_OK);
  }
  return status;
}

static char* ReadFile(const char* path) {
  FILE* f = fopen(path, "rb");
  long size;
  char* text;
  if (f == NULL) return NULL;
  fseek(f, 0, SEEK_END);
  size = ftell(f);
  fseek(f, 0, SEEK_SET);
  text = (char*)malloc((size_t)size + 1);
  if (text != NULL && fread(text, 1, (size_t)size, f) == (size_t)size) {
    text[size] = '\0';
  } else {
    free(text);
    text = NULL;
  }
  fclose(f);
  return text;
}

static void TestRestClosedForm(void) {
  /* At rest the robot obeys G(q) = tau + tau_d (docs/conventions.md section 6: M ddq + C dq + G = tau + tau_d), and
   * friction is zero at dq = 0, so the estimate converges to tau_int = G(q) - tau: two constant motor
   * torques at the same posture give estimates that differ by exactly minus their difference,
   * whatever G is. */
  char error[1024];
  wg2_ndo* ndo = NULL;
  const double q[2] = {0.2, -0.3};
  const double tau_a[2] = {0.0, 0.0}, tau_b[2] = {0.1, -0.05};
  double est_a[2], est_b[2];
  unsigned status;
  CHECK(wg2_ndo_create(NULL, WG2_TEST_GAINS_JSON, &ndo, error, sizeof error) == WG2_NDO_OK);
  if (ndo == NULL) {
    fprintf(stderr, "create: %s\n", error);
    ++failures;
    return;
  }
  CHECK(wg2_ndo_dof(ndo) == 2);
  CHECK(wg2_ndo_rate_hz(ndo) == 1000.0);
  status = RunAtRest(ndo, q, tau_a, est_a);
  CHECK(status == WG2_NDO_STATUS_OK);
  CHECK(wg2_ndo_reset(ndo) == WG2_NDO_OK);
  status = RunAtRest(ndo, q, tau_b, est_b);
  CHECK(status == WG2_NDO_STATUS_OK);
  CHECK(fabs((est_a[0] - est_b[0]) - (tau_b[0] - tau_a[0])) < REST_TOLERANCE);
  CHECK(fabs((est_a[1] - est_b[1]) - (tau_b[1] - tau_a[1])) < REST_TOLERANCE);
  /* Gravity acts on the WG2 at this posture: the estimate is not simply -tau. */
  CHECK(fabs(est_a[0]) + fabs(est_a[1]) > 1e-3);
  wg2_ndo_destroy(ndo);
}

static void TestFaultsHoldTheEstimate(void) {
  char error[1024];
  wg2_ndo* ndo = NULL;
  const double q[2] = {0.1, 0.2}, dq[2] = {0.5, -0.5}, tau[2] = {0.05, 0.01};
  const double bad_q[2] = {NAN, 0.2};
  double held[2], out[2], fri[2], tau_d[2];
  uint32_t status = 0;
  int k;
  CHECK(wg2_ndo_create("", WG2_TEST_GAINS_JSON, &ndo, error, sizeof error) == WG2_NDO_OK);
  if (ndo == NULL) return;
  CHECK(wg2_ndo_step(ndo, 0.0, q, dq, tau, NULL, NULL, held, &status) == WG2_NDO_OK);
  CHECK(status == 0);
  for (k = 1; k < 100; ++k) wg2_ndo_step(ndo, k * kH, q, dq, tau, tau_d, fri, held, &status);
  /* tau_int_hat = tau_d_hat + tau_fri_hat (docs/conventions.md section 6). */
  CHECK(held[0] == tau_d[0] + fri[0] || fabs(held[0] - (tau_d[0] + fri[0])) < 1e-15);
  CHECK(wg2_ndo_step(ndo, 100 * kH, bad_q, dq, tau, NULL, NULL, out, &status) == WG2_NDO_OK);
  CHECK((status & WG2_NDO_STATUS_NON_FINITE_INPUT) != 0);
  CHECK(out[0] == held[0] && out[1] == held[1]);
  /* A late sample (3 h after the last timestamp) is a time-step fault; the next one resumes. */
  CHECK(wg2_ndo_step(ndo, 103 * kH, q, dq, tau, NULL, NULL, out, &status) == WG2_NDO_OK);
  CHECK((status & WG2_NDO_STATUS_TIME_STEP_MISMATCH) != 0);
  CHECK(wg2_ndo_step(ndo, 104 * kH, q, dq, tau, NULL, NULL, out, &status) == WG2_NDO_OK);
  CHECK((status & WG2_NDO_STATUS_FAULT_MASK) == 0);
  /* Null inputs are argument errors; null outputs are allowed. */
  CHECK(wg2_ndo_step(ndo, 105 * kH, NULL, dq, tau, NULL, NULL, out, &status) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_ndo_step(NULL, 105 * kH, q, dq, tau, NULL, NULL, out, &status) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_ndo_step(ndo, 105 * kH, q, dq, tau, NULL, NULL, NULL, NULL) == WG2_NDO_OK);
  CHECK(wg2_ndo_reset(NULL) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_ndo_dof(NULL) == 0);
  wg2_ndo_destroy(ndo);
  wg2_ndo_destroy(NULL);
}

static void TestHeaderGivesTheSameObserverAsTheFile(void) {
  char error[1024];
  wg2_ndo *from_file = NULL, *from_header = NULL;
  double a[2], b[2], q[2], dq[2], tau[2];
  uint32_t sa = 0, sb = 0;
  int k, differences = 0;
  CHECK(wg2_ndo_create(NULL, WG2_TEST_GAINS_JSON, &from_file, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_ndo_create_from_gain_data(&wg2_gains, &from_header, error, sizeof error) == WG2_NDO_OK);
  if (from_file == NULL || from_header == NULL) {
    fprintf(stderr, "create: %s\n", error);
    ++failures;
    wg2_ndo_destroy(from_file);
    wg2_ndo_destroy(from_header);
    return;
  }
  CHECK(WG2_GAINS_DOF == 2 && WG2_GAINS_RATE_HZ == 1000.0);
  CHECK(WG2_GAINS_RATE_HZ / 3 > 333.0); /* a double literal, not an int */
  for (k = 0; k < 2000; ++k) {
    const double t = k * kH;
    q[0] = 0.5 * sin(2.0 * t);
    q[1] = 0.3 * cos(3.0 * t);
    dq[0] = 1.0 * cos(2.0 * t);
    dq[1] = -0.9 * sin(3.0 * t);
    tau[0] = 0.2 * sin(5.0 * t);
    tau[1] = 0.05 * cos(7.0 * t);
    wg2_ndo_step(from_file, t, q, dq, tau, NULL, NULL, a, &sa);
    wg2_ndo_step(from_header, t, q, dq, tau, NULL, NULL, b, &sb);
    if (memcmp(a, b, sizeof a) != 0 || sa != sb) ++differences;
  }
  CHECK(differences == 0);
  wg2_ndo_destroy(from_file);
  wg2_ndo_destroy(from_header);
}

static void TestRefusals(void) {
  char error[2048];
  wg2_ndo* ndo = (wg2_ndo*)&error; /* must be reset to NULL on failure */
  char *json, *rate, tampered_path[1024];
  FILE* f;
  CHECK(wg2_ndo_create(NULL, "/nonexistent/gains.json", &ndo, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(ndo == NULL);
  CHECK(strstr(error, "/nonexistent/gains.json") != NULL);
  CHECK(wg2_ndo_create(NULL, NULL, &ndo, error, sizeof error) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_ndo_create(NULL, WG2_TEST_GAINS_JSON, NULL, error, sizeof error) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_ndo_create_from_gain_data(NULL, &ndo, error, sizeof error) == WG2_NDO_ERROR_ARGUMENT);
  /* A short error buffer is truncated, not overrun. */
  error[8] = 'x';
  CHECK(wg2_ndo_create(NULL, "/nonexistent/gains.json", &ndo, error, 8) == WG2_NDO_ERROR_INPUT);
  CHECK(strlen(error) == 7 && error[8] == 'x');

  /* The certificate claims 10 Hz: the discrete-time hypothesis fails and the gate refuses it. */
  json = ReadFile(WG2_TEST_GAINS_JSON);
  CHECK(json != NULL);
  if (json == NULL) return;
  rate = strstr(json, "\"rate_hz\": 1000.0");
  CHECK(rate != NULL);
  if (rate != NULL) memcpy(rate, "\"rate_hz\":   10.0", strlen("\"rate_hz\": 1000.0"));
  snprintf(tampered_path, sizeof tampered_path, "%s.tampered.json", WG2_TEST_GAINS_JSON);
  f = fopen(tampered_path, "wb");
  CHECK(f != NULL);
  if (f != NULL) {
    fputs(json, f);
    fclose(f);
    CHECK(wg2_ndo_create(NULL, tampered_path, &ndo, error, sizeof error) == WG2_NDO_ERROR_REFUSED);
    CHECK(ndo == NULL);
    CHECK(strstr(error, "discrete") != NULL);
    remove(tampered_path);
  }
  free(json);
  CHECK(strcmp(wg2_ndo_result_string(WG2_NDO_ERROR_REFUSED), "refused") == 0);
}

/* wg2_ndo_step_many is a loop of wg2_ndo_step, to the bit. */
static void TestStepManyIsTheLoopOfStep(void) {
  enum { kSamples = 500 };
  static double t[kSamples], q[2 * kSamples], dq[2 * kSamples], tau[2 * kSamples];
  static double int_many[2 * kSamples], d_many[2 * kSamples];
  static uint32_t status_many[kSamples];
  char error[2048];
  wg2_ndo *a = NULL, *b = NULL;
  int k, differences = 0;
  for (k = 0; k < kSamples; ++k) {
    t[k] = k * kH;
    q[2 * k] = 0.3 * sin(2.0 * t[k]);
    q[2 * k + 1] = -0.2 + 0.1 * cos(3.0 * t[k]);
    dq[2 * k] = 0.6 * cos(2.0 * t[k]);
    dq[2 * k + 1] = -0.3 * sin(3.0 * t[k]);
    tau[2 * k] = 0.05 * sin(t[k]);
    tau[2 * k + 1] = 0.02;
  }
  CHECK(wg2_ndo_create(NULL, WG2_TEST_GAINS_JSON, &a, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_ndo_create(NULL, WG2_TEST_GAINS_JSON, &b, error, sizeof error) == WG2_NDO_OK);
  if (a == NULL || b == NULL) return;
  CHECK(wg2_ndo_step_many(a, kSamples, t, q, dq, tau, d_many, NULL, int_many, status_many) == WG2_NDO_OK);
  for (k = 0; k < kSamples; ++k) {
    double d[2], i[2];
    uint32_t status;
    wg2_ndo_step(b, t[k], q + 2 * k, dq + 2 * k, tau + 2 * k, d, NULL, i, &status);
    if (memcmp(d, d_many + 2 * k, sizeof d) != 0 || memcmp(i, int_many + 2 * k, sizeof i) != 0 ||
        status != status_many[k]) {
      ++differences;
    }
  }
  CHECK(differences == 0);
  CHECK(status_many[kSamples - 1] == WG2_NDO_STATUS_OK);
  CHECK(wg2_ndo_step_many(a, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL) == WG2_NDO_OK);
  CHECK(wg2_ndo_step_many(a, 1, t, NULL, dq, tau, NULL, NULL, NULL, NULL) == WG2_NDO_ERROR_ARGUMENT);
  wg2_ndo_destroy(a);
  wg2_ndo_destroy(b);
}

/* Logs from arrays get wg2-replay's checks: increasing times, and the certificate's rate. */
static void TestLogsFromArrays(void) {
  double t[4] = {0.0, 0.001, 0.002, 0.003}, q[8] = {0}, dq[8] = {0}, tau[8] = {0}, out[8];
  char error[2048];
  wg2_log* log = NULL;
  CHECK(wg2_log_create("mine", 2, 4, t, q, dq, tau, &log, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_log_samples(log) == 4 && wg2_log_dof(log) == 2 && wg2_log_extra_count(log) == 0);
  CHECK(wg2_log_check_rate(log, 1000.0, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_log_check_rate(log, 500.0, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(strstr(error, "mine: t:") != NULL && strstr(error, "(1000 Hz)") != NULL && strstr(error, "500 Hz") != NULL);
  q[5] = 0.25; /* sample 2, joint 2 */
  wg2_log_destroy(log);
  CHECK(wg2_log_create(NULL, 2, 4, t, q, dq, tau, &log, error, sizeof error) == WG2_NDO_OK);
  CHECK(wg2_log_copy(log, NULL, out, NULL, NULL) == WG2_NDO_OK);
  CHECK(memcmp(out, q, sizeof q) == 0);
  CHECK(wg2_log_extra_name(log, 0) == NULL);
  wg2_log_destroy(log);
  t[2] = 0.001;
  log = (wg2_log*)&error;
  CHECK(wg2_log_create(NULL, 2, 4, t, q, dq, tau, &log, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(log == NULL);
  CHECK(strstr(error, "arrays:3: t: times must increase strictly") != NULL);
  CHECK(wg2_log_create(NULL, 2, 0, t, q, dq, tau, &log, error, sizeof error) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_log_read("/nonexistent/log.csv", 2, &log, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(strstr(error, "/nonexistent/log.csv") != NULL);
  wg2_log_destroy(NULL);
}

/* The model's M(q) is symmetric positive definite, C(q, dq) dq is quadratic in dq, and a bad friction
 * option is refused with its name. */
static void TestModelAndOptions(void) {
  const double q[2] = {0.3, -0.4}, dq[2] = {0.7, -1.1}, dq2[2] = {1.4, -2.2};
  double m[4], c[2], c2[2], g[2];
  char error[2048];
  wg2_model* model = NULL;
  wg2_joint_limits limits;
  wg2_ndo* ndo = NULL;
  wg2_ndo_options options = {"original", NULL};
  CHECK(wg2_model_load(NULL, &model, error, sizeof error) == WG2_NDO_OK);
  if (model == NULL) return;
  CHECK(wg2_model_dof(model) == 2 && wg2_model_rate_hz(model) == 1000.0);
  CHECK(wg2_model_joint_name(model, 1) != NULL && wg2_model_joint_name(model, 2) == NULL);
  CHECK(strcmp(wg2_model_joint_type(model, 0), "revolute") == 0);
  CHECK(wg2_model_joint_limits(model, 0, &limits) == WG2_NDO_OK);
  CHECK(limits.q_min < limits.q_max && limits.dq_max > 0.0 && limits.torque_limit > 0.0);
  CHECK(wg2_model_joint_limits(model, -1, &limits) == WG2_NDO_ERROR_ARGUMENT);
  CHECK(wg2_model_mass_matrix(model, q, m) == WG2_NDO_OK);
  CHECK(fabs(m[1] - m[2]) <= 1e-15 * m[0] && m[0] > 0.0 && m[0] * m[3] - m[1] * m[2] > 0.0);
  CHECK(wg2_model_coriolis(model, q, dq, c) == WG2_NDO_OK);
  CHECK(wg2_model_coriolis(model, q, dq2, c2) == WG2_NDO_OK);
  CHECK(fabs(c2[0] - 4.0 * c[0]) <= 1e-12 * (1.0 + fabs(c2[0])));
  CHECK(fabs(c2[1] - 4.0 * c[1]) <= 1e-12 * (1.0 + fabs(c2[1])));
  CHECK(wg2_model_gravity(model, q, g) == WG2_NDO_OK);
  CHECK(isfinite(g[0]) && isfinite(g[1]));
  CHECK(wg2_model_gravity(model, NULL, g) == WG2_NDO_ERROR_ARGUMENT);
  wg2_model_destroy(model);
  CHECK(wg2_model_load("/nonexistent/model.yaml", &model, error, sizeof error) == WG2_NDO_ERROR_INPUT);
  CHECK(model == NULL && strstr(error, "/nonexistent/model.yaml") != NULL);

  CHECK(wg2_ndo_create_with_options(NULL, WG2_TEST_GAINS_JSON, &options, &ndo, error, sizeof error) ==
        WG2_NDO_OK);
  wg2_ndo_destroy(ndo);
  options.friction_form = "stribeck";
  CHECK(wg2_ndo_create_with_options(NULL, WG2_TEST_GAINS_JSON, &options, &ndo, error, sizeof error) ==
        WG2_NDO_ERROR_INPUT);
  CHECK(strstr(error, "friction_form") != NULL && strstr(error, "stribeck") != NULL);
}

int main(void) {
  TestRestClosedForm();
  TestStepManyIsTheLoopOfStep();
  TestLogsFromArrays();
  TestModelAndOptions();
  TestFaultsHoldTheEstimate();
  TestHeaderGivesTheSameObserverAsTheFile();
  TestRefusals();
  if (failures == 0) printf("c_api_test: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
