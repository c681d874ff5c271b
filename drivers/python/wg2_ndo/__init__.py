"""wg2_ndo: the certified nonlinear disturbance observer (Mohammadi et al. 2013, as used on the WG2 by
Saadatzi, Long and Celik 2015) from Python, over the shared library libwg2_ndo (drivers/wg2_ndo.h).

    import wg2_ndo
    obs = wg2_ndo.Observer.from_files("examples/wg2/wg2.yaml", "wg2-gains.json")
    est = obs.step(q, dq, tau)                  # one 1 kHz sample
    run = obs.estimate_log("recording.csv")     # a whole log, as wg2-replay
    model = wg2_ndo.load_model("examples/wg2/wg2.yaml")
    model.M(q), model.C_dq(q, dq), model.G(q)

Only the standard library is needed; with numpy (Debian python3-numpy) results are numpy arrays,
otherwise lists. Errors are exceptions carrying the library's message (wg2_ndo.errors)."""

import os

from . import _location
from ._arrays import HAVE_NUMPY
from ._capi import library_path
from .errors import ArgumentError, CertificateRefused, InputError, InternalError, Wg2Error
from .model import JointLimits, Model, load_model
from .observer import (FAULT_MASK, Estimate, Estimates, Observer, RecordedLog, Status, read_log)

__version__ = _location.VERSION

__all__ = [
    "ArgumentError", "CertificateRefused", "Estimate", "Estimates", "FAULT_MASK", "HAVE_NUMPY",
    "InputError", "InternalError", "JointLimits", "Model", "Observer", "RecordedLog", "Status",
    "Wg2Error", "command", "library_path", "load_model", "read_log",
]


def command(name):
    """The path of one of the project's commands (wg2-design-gains, wg2-simulate, ...) installed or
    built with this package; $WG2_NDO_BIN_DIR overrides its directory."""
    directory = os.environ.get("WG2_NDO_BIN_DIR") or _location.bin_dir()
    return os.path.join(directory, name)
