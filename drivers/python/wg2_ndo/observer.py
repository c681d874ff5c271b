"""The certified NDO (paper eqs 3-7) from Python: an observer made through the certificate gate, one
step at a time or a whole recorded log at once, bit for bit what wg2-replay computes."""

import collections
import collections.abc
import ctypes
import enum

from . import _arrays, _capi
from .errors import ArgumentError


class Status(enum.IntFlag):
    """Status bits of a step (drivers/wg2_ndo.h). Fault bits: the sample was not used, the outputs
    hold the last good estimate, and the observer resumes by itself with the next valid sample."""
    OK = 0
    NON_FINITE_INPUT = 1 << 0    # fault: NaN or Inf in an input
    INPUT_OUT_OF_RANGE = 1 << 1  # fault: beyond the sanity limits
    TIME_STEP_MISMATCH = 1 << 2  # fault: t - t_prev more than 5% off 1 / rate_hz (late or dropped sample)
    OUTSIDE_WORKSPACE = 1 << 3   # not a fault: outside the certified box
    NOT_INITIALISED = 1 << 4     # no valid sample yet
    NUMERICAL_FAULT = 1 << 5     # fault: non-finite state (held)


FAULT_MASK = (Status.NON_FINITE_INPUT | Status.INPUT_OUT_OF_RANGE | Status.TIME_STEP_MISMATCH
              | Status.NUMERICAL_FAULT)


class Estimate(collections.namedtuple("Estimate", "tau_d_hat tau_fri_hat tau_int_hat status")):
    """One step's estimates [N*m or N, per joint]: the lumped disturbance, the friction model's part
    and the interaction torque, with the step's Status."""
    __slots__ = ()

    @property
    def fault(self):
        """True when the sample was not used (the estimates are the last good ones)."""
        return bool(self.status & FAULT_MASK)


class Estimates(collections.namedtuple("Estimates", "t tau_d_hat tau_fri_hat tau_int_hat status")):
    """A whole log's estimates: t [samples]; tau_d_hat, tau_fri_hat, tau_int_hat [samples x joints];
    status [samples] (integers of Status bits). numpy arrays, or lists without numpy: the columns of
    wg2-replay's estimates CSV."""
    __slots__ = ()


class RecordedLog(collections.namedtuple("RecordedLog", "t q dq tau extra")):
    """A log read as wg2-replay reads it: t [samples]; q, dq, tau [samples x joints]; extra a dict of
    its further columns (a simulated log's truth, say) [samples]."""
    __slots__ = ()


class _Log(_capi.OwnedHandle):
    """An owned wg2_log handle."""

    def __init__(self, handle):
        self._own(handle, _capi.lib.wg2_log_destroy)

    @property
    def handle(self):
        return self._handle


def _read_log(path, dof):
    handle = ctypes.c_void_p()
    error = _capi.error_buffer()
    _capi.check(_capi.lib.wg2_log_read(_capi.encode_path(path, "log"), dof, ctypes.byref(handle),
                                       error, len(error)), error)
    return _Log(handle)


def _log_from_arrays(log, dof):
    """A wg2_log from a mapping or object with t, q, dq, tau (samples x dof)."""
    def field(name):
        if isinstance(log, collections.abc.Mapping):
            if name not in log:
                raise ArgumentError(f"the log has no '{name}'")
            return log[name]
        if not hasattr(log, name):
            raise TypeError("a log is a path, or a mapping or object with t, q, dq and tau, got "
                            f"{type(log).__name__}")
        return getattr(log, name)
    t_keep, t_ptr, samples = _arrays.table(field("t"), "t", None)
    keeps = [t_keep]
    pointers = []
    for name in ("q", "dq", "tau"):
        keep, pointer, rows = _arrays.table(field(name), name, dof)
        if rows != samples:
            raise ArgumentError(f"{name} has {rows} samples, t has {samples}")
        keeps.append(keep)
        pointers.append(pointer)
    if samples == 0:
        raise ArgumentError("the log has no samples")
    handle = ctypes.c_void_p()
    error = _capi.error_buffer()
    _capi.check(_capi.lib.wg2_log_create(b"arrays", dof, samples, t_ptr, *pointers,
                                         ctypes.byref(handle), error, len(error)), error)
    return _Log(handle)


def _log_contents(log):
    lib = _capi.lib
    samples = lib.wg2_log_samples(log.handle)
    dof = lib.wg2_log_dof(log.handle)
    t = _arrays.DoubleBuffer(samples)
    q, dq, tau = (_arrays.DoubleBuffer(samples * dof) for _ in range(3))
    _capi.check(lib.wg2_log_copy(log.handle, t.pointer, q.pointer, dq.pointer, tau.pointer))
    extra = {}
    for c in range(lib.wg2_log_extra_count(log.handle)):
        values = _arrays.DoubleBuffer(samples)
        _capi.check(lib.wg2_log_copy_extra(log.handle, c, values.pointer))
        extra[lib.wg2_log_extra_name(log.handle, c).decode()] = values.values()
    return samples, dof, t, q, dq, tau, extra


def read_log(path, dof):
    """A recorded log of `dof` joints (README.md, "File formats"), read and checked as wg2-replay
    reads it; a refused log raises InputError naming the file, line and column."""
    samples, dof, t, q, dq, tau, extra = _log_contents(_read_log(path, dof))
    shape = (samples, dof)
    return RecordedLog(t.values(), q.values(shape), dq.values(shape), tau.values(shape), extra)


class Observer(_capi.OwnedHandle):
    """A certified NDO. Make it with Observer.from_files(model, certificate): the certificate gate
    (the model's SHA-256 and the independent verification, about a second) runs first, and a
    refused certificate raises CertificateRefused with the gate's reasons.

        obs = Observer.from_files("examples/wg2/wg2.yaml", "wg2-gains.json")
        est = obs.step(q, dq, tau)          # every 1 / obs.rate_hz seconds
        if not est.fault: use(est.tau_int_hat)

    An Observer is used by one thread at a time; it may be garbage-collected at any time."""

    def __init__(self, handle):
        if not isinstance(handle, ctypes.c_void_p) or not handle:
            raise TypeError("make an Observer with Observer.from_files(model, certificate)")
        self._own(handle, _capi.lib.wg2_ndo_destroy)
        self.dof = _capi.lib.wg2_ndo_dof(handle)
        self.rate_hz = _capi.lib.wg2_ndo_rate_hz(handle)
        self._steps = 0
        n = self.dof
        self._out = [(ctypes.c_double * n)() for _ in range(3)]
        self._status = ctypes.c_uint32()

    @classmethod
    def from_files(cls, model, certificate, friction_form=None, friction_placement=None):
        """The observer of `certificate` (a wg2-design-gains JSON) for `model` (a model YAML; None:
        the built-in WG2). friction_form ("original", "simplified", "smooth") and
        friction_placement ("inside", "after") override the model's, as the commands'
        --friction-form and --friction-placement do."""
        if certificate is None:
            raise ArgumentError("a certificate file is required")
        options = _capi.NdoOptions(_option(friction_form, "friction_form"),
                                   _option(friction_placement, "friction_placement"))
        handle = ctypes.c_void_p()
        error = _capi.error_buffer()
        _capi.check(_capi.lib.wg2_ndo_create_with_options(
            _capi.encode_path(model, "model"), _capi.encode_path(certificate, "certificate"),
            ctypes.byref(options), ctypes.byref(handle), error, len(error)), error)
        return cls(handle)

    def _live_handle(self):
        if not self._handle:
            raise ArgumentError("the observer is closed")
        return self._handle

    def step(self, q, dq, tau, t=None):
        """One sample: q [rad or m], dq [rad/s or m/s], tau [N*m or N], one entry per joint, at time
        t [s] (None: 1 / rate_hz after the previous step, from 0 after a reset). NaN and Inf are
        sensor glitches, not errors: the step is flagged NON_FINITE_INPUT and holds the last
        estimate, as in the real-time loop."""
        handle = self._live_handle()
        n = self.dof
        _, q_ptr = _arrays.doubles(q, "q", n)
        _, dq_ptr = _arrays.doubles(dq, "dq", n)
        _, tau_ptr = _arrays.doubles(tau, "tau", n)
        if t is None:
            t = self._steps / self.rate_hz
        elif isinstance(t, bool) or not isinstance(t, (int, float)):
            raise TypeError(f"t must be a number, got {type(t).__name__}")
        d, f, i = self._out
        _capi.check(_capi.lib.wg2_ndo_step(handle, float(t), q_ptr, dq_ptr, tau_ptr, d, f, i,
                                           ctypes.byref(self._status)))
        self._steps += 1
        return Estimate(_vector(d), _vector(f), _vector(i), Status(self._status.value))

    def reset(self):
        """The next valid sample restarts the estimate from zero (and step's clock from t = 0)."""
        _capi.check(_capi.lib.wg2_ndo_reset(self._live_handle()))
        self._steps = 0

    def estimate_log(self, log):
        """Runs a whole recorded log as wg2-replay does and returns its Estimates: bit for bit the
        columns of wg2-replay's CSV for the same model, certificate and log (the library runs
        wg2-replay's own code on a fresh observer of these gains; step() runs the fixed-size
        real-time observer, which agrees with it to about 1e-16 relative). This observer's own
        state is not changed.

        `log` is a log file's path, or a mapping or object with t [samples] and q, dq, tau
        [samples x joints] (numpy arrays or nested sequences). Its times must be finite and strictly
        increasing (InputError names the offending row), at the certificate's rate: a median step
        of 1 / rate_hz within 5% (InputError otherwise). Jitter within 5% of the step is integrated;
        the sample after a dropped row or an irregular step is held, with TIME_STEP_MISMATCH."""
        handle = self._live_handle()
        if isinstance(log, (str, bytes)) or hasattr(log, "__fspath__"):
            c_log = _read_log(log, self.dof)
        else:
            c_log = _log_from_arrays(log, self.dof)
        samples, n, t, _, _, _, _ = _log_contents(c_log)
        d, f, i = (_arrays.DoubleBuffer(samples * n) for _ in range(3))
        status = _arrays.StatusBuffer(samples)
        error = _capi.error_buffer()
        _capi.check(_capi.lib.wg2_ndo_replay_log(handle, c_log.handle, d.pointer, f.pointer,
                                                 i.pointer, status.pointer, error, len(error)),
                    error)
        shape = (samples, n)
        return Estimates(t.values(), d.values(shape), f.values(shape), i.values(shape),
                         status.values())

    def __repr__(self):
        return f"Observer(dof={self.dof}, rate_hz={self.rate_hz:g})"


def _option(value, name):
    if value is None or value == "":
        return None
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, got {type(value).__name__}")
    return value.encode()


def _vector(array):
    values = list(array)
    if _arrays.np is not None:
        return _arrays.np.array(values)
    return tuple(values)

