/* wg2_ndo_sfun: the certified NDO as a level-2 C S-function for Simulink, over the shared library
 * libwg2_ndo.so (drivers/wg2_ndo.h). See README.md in this folder for building it with mex, the mask
 * and the ports. It cannot be compiled without MATLAB's headers (simstruc.h); everything it calls is
 * tested through the C interface's tests (tests/drivers/c_api_test.c, c_api_dlopen_test.c).
 *
 * Parameters (strings):  1 model YAML path ('' = the built-in WG2)
 *                        2 certificate JSON path (from wg2-design-gains)
 * Inputs  (n = the model's joints, contiguous doubles):  1 q [rad or m]  2 dq [rad/s or m/s]
 *                                                        3 tau [N*m or N] (motor torque at the joint)
 * Outputs: 1 tau_int_hat [n]  2 tau_d_hat [n]  3 tau_fri_hat [n]  4 status [1] (the bits of
 *          WG2_NDO_STATUS_*, as a double; fault bits mean the outputs hold the last good estimate)
 * Sample time: discrete, 1 / the model's rate_hz (the certificate is proven for that rate only).
 *
 * The observer is made in mdlStart, through the certificate gate (the model's SHA-256 and the
 * independent verification, about a second): a refused certificate stops the simulation with the
 * gate's reasons. mdlOutputs is real-time safe (no allocation for two joints, no locks, no I/O). */
#define S_FUNCTION_NAME wg2_ndo_sfun
#define S_FUNCTION_LEVEL 2

#include <stdio.h>

#include "simstruc.h"
#include "drivers/wg2_ndo.h"

enum { kModelParam = 0, kCertificateParam = 1, kParamCount = 2 };
enum { kQ = 0, kDq = 1, kTau = 2, kInputCount = 3 };
enum { kTauIntHat = 0, kTauDHat = 1, kTauFriHat = 2, kStatus = 3, kOutputCount = 4 };

/* Simulink keeps the pointer given to ssSetErrorStatus: the message must outlive the call. */
static char g_error[4096];

/* A string parameter, allocated with mxArrayToString (free it with mxFree); NULL when it is not a
 * string. */
static char* StringParam(SimStruct* S, int index) {
  const mxArray* value = ssGetSFcnParam(S, index);
  if (value == NULL || !mxIsChar(value)) return NULL;
  return mxArrayToString(value);
}

#define MDL_CHECK_PARAMETERS
static void mdlCheckParameters(SimStruct* S) {
  if (!mxIsChar(ssGetSFcnParam(S, kModelParam))) {
    ssSetErrorStatus(S, "wg2_ndo_sfun: parameter 1 (model) must be a path string ('' for the WG2)");
    return;
  }
  if (!mxIsChar(ssGetSFcnParam(S, kCertificateParam)) ||
      mxGetNumberOfElements(ssGetSFcnParam(S, kCertificateParam)) == 0) {
    ssSetErrorStatus(S, "wg2_ndo_sfun: parameter 2 (certificate) must be a non-empty path string");
  }
}

/* The joint count and rate come from the model file (loading it is quick; the verification runs
 * in mdlStart). */
static int LoadModelFacts(SimStruct* S, int* dof, double* rate_hz) {
  char* model_path = StringParam(S, kModelParam);
  wg2_model* model = NULL;
  const wg2_ndo_result result =
      wg2_model_load(model_path, &model, g_error, sizeof g_error);
  if (model_path != NULL) mxFree(model_path);
  if (result != WG2_NDO_OK) {
    ssSetErrorStatus(S, g_error);
    return 0;
  }
  *dof = wg2_model_dof(model);
  *rate_hz = wg2_model_rate_hz(model);
  wg2_model_destroy(model);
  return 1;
}

static void mdlInitializeSizes(SimStruct* S) {
  int dof = 0, i;
  double rate_hz = 0.0;
  ssSetNumSFcnParams(S, kParamCount);
  if (ssGetNumSFcnParams(S) != ssGetSFcnParamsCount(S)) return; /* Simulink reports the mismatch */
  mdlCheckParameters(S);
  if (ssGetErrorStatus(S) != NULL) return;
  ssSetSFcnParamTunable(S, kModelParam, SS_PRM_NOT_TUNABLE);
  ssSetSFcnParamTunable(S, kCertificateParam, SS_PRM_NOT_TUNABLE);
  if (!LoadModelFacts(S, &dof, &rate_hz)) return;

  if (!ssSetNumInputPorts(S, kInputCount)) return;
  for (i = 0; i < kInputCount; ++i) {
    ssSetInputPortWidth(S, i, dof);
    ssSetInputPortDataType(S, i, SS_DOUBLE);
    ssSetInputPortDirectFeedThrough(S, i, 1);
    ssSetInputPortRequiredContiguous(S, i, 1);
  }
  if (!ssSetNumOutputPorts(S, kOutputCount)) return;
  for (i = 0; i < kStatus; ++i) {
    ssSetOutputPortWidth(S, i, dof);
    ssSetOutputPortDataType(S, i, SS_DOUBLE);
  }
  ssSetOutputPortWidth(S, kStatus, 1);
  ssSetOutputPortDataType(S, kStatus, SS_DOUBLE);

  ssSetNumSampleTimes(S, 1);
  ssSetNumPWork(S, 1); /* the wg2_ndo handle */
  ssSetNumRWork(S, 1); /* the sample period */
  ssSetOptions(S, SS_OPTION_EXCEPTION_FREE_CODE);
}

static void mdlInitializeSampleTimes(SimStruct* S) {
  int dof = 0;
  double rate_hz = 0.0;
  if (!LoadModelFacts(S, &dof, &rate_hz)) return;
  ssSetSampleTime(S, 0, 1.0 / rate_hz);
  ssSetOffsetTime(S, 0, 0.0);
}

#define MDL_START
static void mdlStart(SimStruct* S) {
  char* model_path = StringParam(S, kModelParam);
  char* certificate_path = StringParam(S, kCertificateParam);
  wg2_ndo* ndo = NULL;
  const wg2_ndo_result result =
      wg2_ndo_create(model_path, certificate_path, &ndo, g_error, sizeof g_error);
  if (model_path != NULL) mxFree(model_path);
  if (certificate_path != NULL) mxFree(certificate_path);
  ssGetPWork(S)[0] = ndo;
  if (result != WG2_NDO_OK) {
    ssSetErrorStatus(S, g_error); /* names the file and field, or the gate's reasons */
    return;
  }
  if (wg2_ndo_dof(ndo) != ssGetInputPortWidth(S, kQ)) {
    snprintf(g_error, sizeof g_error, "wg2_ndo_sfun: the certificate is for %d joints, the ports have %d",
             wg2_ndo_dof(ndo), (int)ssGetInputPortWidth(S, kQ));
    ssSetErrorStatus(S, g_error);
  }
}

static void mdlOutputs(SimStruct* S, int_T tid) {
  wg2_ndo* ndo = (wg2_ndo*)ssGetPWork(S)[0];
  uint32_t status = WG2_NDO_STATUS_NOT_INITIALISED;
  (void)tid;
  if (ndo == NULL) return;
  /* The simulation time is the sample's timestamp: the observer checks each step against
   * 1 / rate_hz and flags (and skips) a sample that is not on its grid. */
  wg2_ndo_step(ndo, ssGetT(S), ssGetInputPortRealSignal(S, kQ), ssGetInputPortRealSignal(S, kDq),
               ssGetInputPortRealSignal(S, kTau), ssGetOutputPortRealSignal(S, kTauDHat),
               ssGetOutputPortRealSignal(S, kTauFriHat), ssGetOutputPortRealSignal(S, kTauIntHat),
               &status);
  ssGetOutputPortRealSignal(S, kStatus)[0] = (real_T)status;
}

static void mdlTerminate(SimStruct* S) {
  wg2_ndo_destroy((wg2_ndo*)ssGetPWork(S)[0]); /* NULL is allowed */
  ssGetPWork(S)[0] = NULL;
}

#ifdef MATLAB_MEX_FILE
#include "simulink.c" /* the MEX-file interface */
#else
/* The file paths are read with the mx API, which generated code does not have; for a target, build
 * the observer from the header of `wg2-design-gains --emit-header` (wg2_ndo_create_from_gain_data). */
#error "wg2_ndo_sfun is a MEX S-function for simulation: build it with mex (README.md)"
#endif
