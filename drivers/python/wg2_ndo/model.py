"""A robot model for analysis: its joints, limits and the rigid-body terms M(q), C(q, dq) dq and G(q)
of the one templated dynamics the observer runs (observer/dynamics.h)."""

import collections
import ctypes

from . import _arrays, _capi
from .errors import ArgumentError

JointLimits = collections.namedtuple("JointLimits", "q_min q_max dq_max torque_limit")
JointLimits.__doc__ = ("The certified workspace of a joint: q in [q_min, q_max] [rad or m], |dq| <= "
                       "dq_max [rad/s or m/s]; |tau| <= torque_limit [N*m or N].")


class Model(_capi.OwnedHandle):
    """A loaded, validated model (load_model). Not thread-safe: one thread at a time."""

    def __init__(self, handle):
        if not isinstance(handle, ctypes.c_void_p) or not handle:
            raise TypeError("load a Model with load_model(path)")
        lib = _capi.lib
        self._own(handle, lib.wg2_model_destroy)
        self.dof = lib.wg2_model_dof(handle)
        self.name = lib.wg2_model_name(handle).decode("utf-8", "replace")
        self.rate_hz = lib.wg2_model_rate_hz(handle)
        self.joint_names = [lib.wg2_model_joint_name(handle, i).decode("utf-8", "replace")
                            for i in range(self.dof)]
        self.joint_types = [lib.wg2_model_joint_type(handle, i).decode() for i in range(self.dof)]
        limits = []
        for i in range(self.dof):
            c = _capi.JointLimits()
            _capi.check(lib.wg2_model_joint_limits(handle, i, ctypes.byref(c)))
            limits.append(JointLimits(c.q_min, c.q_max, c.dq_max, c.torque_limit))
        self.limits = limits

    def _live(self):
        if not self._handle:
            raise ArgumentError("the model is closed")
        return self._handle

    def M(self, q):
        """The mass matrix M(q) [dof x dof]."""
        n = self.dof
        _, q_ptr = _arrays.doubles(q, "q", n, finite=True)
        out = _arrays.DoubleBuffer(n * n)
        _capi.check(_capi.lib.wg2_model_mass_matrix(self._live(), q_ptr, out.pointer))
        return out.values((n, n))

    def C_dq(self, q, dq):
        """The Coriolis and centrifugal torques C(q, dq) dq [dof]."""
        n = self.dof
        _, q_ptr = _arrays.doubles(q, "q", n, finite=True)
        _, dq_ptr = _arrays.doubles(dq, "dq", n, finite=True)
        out = _arrays.DoubleBuffer(n)
        _capi.check(_capi.lib.wg2_model_coriolis(self._live(), q_ptr, dq_ptr, out.pointer))
        return out.values()

    def G(self, q):
        """The gravity torques G(q) [dof]."""
        n = self.dof
        _, q_ptr = _arrays.doubles(q, "q", n, finite=True)
        out = _arrays.DoubleBuffer(n)
        _capi.check(_capi.lib.wg2_model_gravity(self._live(), q_ptr, out.pointer))
        return out.values()

    def __repr__(self):
        return f"Model({self.name!r}, dof={self.dof}, joints={self.joint_names})"


def load_model(path=None):
    """Loads and validates a model file (a model YAML; None: the built-in WG2). A model that cannot
    be read or is not physical raises InputError naming the file, line and field."""
    handle = ctypes.c_void_p()
    error = _capi.error_buffer()
    _capi.check(_capi.lib.wg2_model_load(_capi.encode_path(path, "model"), ctypes.byref(handle),
                                         error, len(error)), error)
    return Model(handle)
