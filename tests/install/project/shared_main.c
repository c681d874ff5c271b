/* A C program linked only against the installed shared library (wg2_ndo::ndo_shared): the model the
 * package installs, a certificate made by the installed wg2-design-gains, one second of samples.
 *
 *   outside_shared MODEL CERT   prints "outside shared: ok" and exits 0, or says what failed */
#include <math.h>
#include <stdio.h>

#include "drivers/wg2_ndo.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: outside_shared MODEL CERT\n");
    return 1;
  }
  char error[2048];
  wg2_ndo* ndo = NULL;
  if (wg2_ndo_create(argv[1], argv[2], &ndo, error, sizeof error) != WG2_NDO_OK) {
    fprintf(stderr, "outside_shared: wg2_ndo_create: %s\n", error);
    return 1;
  }
  const double rate = wg2_ndo_rate_hz(ndo);
  double tau_int_hat[2] = {0.0, 0.0};
  uint32_t status = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k / rate;
    const double q[2] = {0.4 * sin(t), -0.2 * cos(2 * t)};
    const double dq[2] = {0.4 * cos(t), 0.4 * sin(2 * t)};
    const double tau[2] = {0.1, 0.02};
    if (wg2_ndo_step(ndo, t, q, dq, tau, NULL, NULL, tau_int_hat, &status) != WG2_NDO_OK) {
      fprintf(stderr, "outside_shared: wg2_ndo_step failed at sample %d\n", k);
      return 1;
    }
  }
  wg2_ndo_destroy(ndo);
  if (status != WG2_NDO_STATUS_OK || !isfinite(tau_int_hat[0]) || !isfinite(tau_int_hat[1])) {
    fprintf(stderr, "outside_shared: status %u, tau_int_hat %g %g\n", status, tau_int_hat[0],
            tau_int_hat[1]);
    return 1;
  }
  printf("outside shared: ok (%d joints, tau_int_hat %.6f %.6f N*m)\n", 2, tau_int_hat[0],
         tau_int_hat[1]);
  return 0;
}
