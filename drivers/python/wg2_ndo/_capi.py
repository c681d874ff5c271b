"""The C interface of libwg2_ndo (drivers/wg2_ndo.h) through ctypes: the library, its prototypes and
the one place its result codes become Python exceptions."""

import ctypes
import os

from . import _location
from .errors import ArgumentError, CertificateRefused, InputError, InternalError, Wg2Error

OK, ERROR_ARGUMENT, ERROR_INPUT, ERROR_REFUSED, ERROR_INTERNAL = range(5)
ERROR_BUFFER_SIZE = 8192  # the gate's reasons for a refusal can run to a few kB

_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_uint32_p = ctypes.POINTER(ctypes.c_uint32)


class NdoOptions(ctypes.Structure):
    _fields_ = [("friction_form", ctypes.c_char_p), ("friction_placement", ctypes.c_char_p)]


class JointLimits(ctypes.Structure):
    _fields_ = [("q_min", ctypes.c_double), ("q_max", ctypes.c_double),
                ("dq_max", ctypes.c_double), ("torque_limit", ctypes.c_double)]


class OwnedHandle:
    """A library handle freed exactly once: by close(), at the end of a with block, or when the
    object is garbage-collected, in any order (each object keeps its own destroy function, so module
    teardown does not matter)."""

    _handle = None

    def _own(self, handle, destroy):
        self._handle = handle
        self._destroy = destroy

    def close(self):
        """Frees the handle now (also done when the object is garbage-collected)."""
        handle, self._handle = self._handle, None
        if handle:
            self._destroy(handle)

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def library_path():
    """The shared library loaded: $WG2_NDO_LIBRARY, else the one this package was built or installed
    with."""
    return os.environ.get("WG2_NDO_LIBRARY") or _location.library()


def _load():
    path = library_path()
    try:
        lib = ctypes.CDLL(path)
    except OSError as e:
        raise ImportError(f"wg2_ndo: cannot load the shared library {path}: {e} (set WG2_NDO_LIBRARY "
                          "to the path of libwg2_ndo.so)") from e
    handle = ctypes.c_void_p
    size = ctypes.c_size_t
    err = (ctypes.c_char_p, size)
    prototypes = {
        "wg2_ndo_create_with_options": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_char_p,
                                                        ctypes.POINTER(NdoOptions),
                                                        ctypes.POINTER(handle), *err]),
        "wg2_ndo_dof": (ctypes.c_int, [handle]),
        "wg2_ndo_rate_hz": (ctypes.c_double, [handle]),
        "wg2_ndo_step": (ctypes.c_int, [handle, ctypes.c_double, _c_double_p, _c_double_p,
                                        _c_double_p, _c_double_p, _c_double_p, _c_double_p,
                                        _c_uint32_p]),
        "wg2_ndo_step_many": (ctypes.c_int, [handle, size, _c_double_p, _c_double_p, _c_double_p,
                                             _c_double_p, _c_double_p, _c_double_p, _c_double_p,
                                             _c_uint32_p]),
        "wg2_ndo_replay_log": (ctypes.c_int, [handle, handle, _c_double_p, _c_double_p, _c_double_p,
                                              _c_uint32_p, *err]),
        "wg2_ndo_reset": (ctypes.c_int, [handle]),
        "wg2_ndo_destroy": (None, [handle]),
        "wg2_log_read": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_int, ctypes.POINTER(handle), *err]),
        "wg2_log_create": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_int, size, _c_double_p,
                                          _c_double_p, _c_double_p, _c_double_p,
                                          ctypes.POINTER(handle), *err]),
        "wg2_log_check_rate": (ctypes.c_int, [handle, ctypes.c_double, *err]),
        "wg2_log_samples": (size, [handle]),
        "wg2_log_dof": (ctypes.c_int, [handle]),
        "wg2_log_extra_count": (ctypes.c_int, [handle]),
        "wg2_log_extra_name": (ctypes.c_char_p, [handle, ctypes.c_int]),
        "wg2_log_copy": (ctypes.c_int, [handle, _c_double_p, _c_double_p, _c_double_p, _c_double_p]),
        "wg2_log_copy_extra": (ctypes.c_int, [handle, ctypes.c_int, _c_double_p]),
        "wg2_log_destroy": (None, [handle]),
        "wg2_model_load": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(handle), *err]),
        "wg2_model_dof": (ctypes.c_int, [handle]),
        "wg2_model_name": (ctypes.c_char_p, [handle]),
        "wg2_model_rate_hz": (ctypes.c_double, [handle]),
        "wg2_model_joint_name": (ctypes.c_char_p, [handle, ctypes.c_int]),
        "wg2_model_joint_type": (ctypes.c_char_p, [handle, ctypes.c_int]),
        "wg2_model_joint_limits": (ctypes.c_int, [handle, ctypes.c_int, ctypes.POINTER(JointLimits)]),
        "wg2_model_mass_matrix": (ctypes.c_int, [handle, _c_double_p, _c_double_p]),
        "wg2_model_coriolis": (ctypes.c_int, [handle, _c_double_p, _c_double_p, _c_double_p]),
        "wg2_model_gravity": (ctypes.c_int, [handle, _c_double_p, _c_double_p]),
        "wg2_model_destroy": (None, [handle]),
    }
    for name, (restype, argtypes) in prototypes.items():
        function = getattr(lib, name)
        function.restype = restype
        function.argtypes = argtypes
    return lib


lib = _load()


def encode_path(path, what):
    """A path (str, bytes or os.PathLike) as the C string the library takes; None stays None."""
    if path is None:
        return None
    try:
        return os.fsencode(path)
    except TypeError:
        raise TypeError(f"{what} must be a path (str, bytes or os.PathLike), got "
                        f"{type(path).__name__}") from None


def error_buffer():
    return ctypes.create_string_buffer(ERROR_BUFFER_SIZE)


def check(result, buffer=None, what=""):
    """Raises the exception of a C result code, with the library's message."""
    if result == OK:
        return
    message = buffer.value.decode("utf-8", "replace") if buffer is not None else ""
    if not message:
        message = what or "the call failed"
    if result == ERROR_ARGUMENT:
        raise ArgumentError(message)
    if result == ERROR_INPUT:
        raise InputError(message)
    if result == ERROR_REFUSED:
        raise CertificateRefused(message)
    if result == ERROR_INTERNAL:
        raise InternalError(message)
    raise Wg2Error(f"{message} (result code {result})")
