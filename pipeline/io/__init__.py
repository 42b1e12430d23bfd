"""Vendor-file readers and writers, conditioning, ingest and the canonical measurement format.

See ``pipeline/io/FORMATS.md`` for the file layouts and the manifest. Only the canonical
measurement is imported eagerly; the rest loads on first use (scipy.signal is slow to
import and most users of this package only read measurements).
"""

from importlib import import_module

from pipeline.io.measurement import Measurement, read_measurement, write_measurement

_LAZY = {
    "CatmanFile": "catman", "read_catman": "catman", "write_catman": "catman",
    "IngestConfig": "config", "InputError": "errors",
    "APPENDIX_M_ANOMALIES": "ifm", "IfmAnomaly": "ifm", "IfmFile": "ifm", "read_ifm": "ifm", "write_ifm": "ifm",
    "IngestReport": "ingest", "ingest": "ingest",
    "ChannelSpec": "manifest", "Manifest": "manifest", "ManifestEntry": "manifest", "load_manifest": "manifest",
}  # fmt: skip

__all__ = ["Measurement", "read_measurement", "write_measurement", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        obj = getattr(import_module(f"pipeline.io.{_LAZY[name]}"), name)
        # importing pipeline.io.ingest binds the *module* here; the function must win
        globals()[name] = obj
        return obj
    raise AttributeError(f"module 'pipeline.io' has no attribute {name!r}")
