"""Exceptions of the wg2_ndo package: each carries the C library's message (which names the file,
row and field, or the certificate gate's reasons)."""


class Wg2Error(Exception):
    """Base of every error the library reports."""


class ArgumentError(Wg2Error, ValueError):
    """An argument the library cannot take: wrong length, non-finite where a number is needed, a
    closed handle."""


class InputError(Wg2Error, ValueError):
    """A model, certificate or log that cannot be read or is invalid."""


class CertificateRefused(Wg2Error):
    """The certificate gate refused the gains: another model, or a hypothesis of the stability
    theorem it could not prove. `reasons` lists the gate's lines."""

    def __init__(self, message):
        super().__init__(message)
        lines = [line.strip() for line in message.splitlines()[1:]]
        self.reasons = [line for line in lines if line]


class InternalError(Wg2Error):
    """Out of memory or an unexpected failure inside the library."""
