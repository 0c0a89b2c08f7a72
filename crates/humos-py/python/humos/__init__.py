"""humos: physical plausibility of human motion (HUMOS, ECCV 2024).

Every computation is in Rust (humos-core); this package re-exports the
extension module ``humos._humos``. Frame and units: z up, metres, seconds,
kilograms. See ``humos.evaluate``.
"""

from humos._humos import (
    METRIC_KEYS,
    OVERRIDES,
    InputError,
    LoadError,
    Motion,
    Protocol,
    ProtocolError,
    Result,
    __version__,
    aggregate,
    evaluate,
    evaluate_batch,
    load,
)

__all__ = [
    "METRIC_KEYS",
    "OVERRIDES",
    "InputError",
    "LoadError",
    "Motion",
    "Protocol",
    "ProtocolError",
    "Result",
    "__version__",
    "aggregate",
    "evaluate",
    "evaluate_batch",
    "load",
]
