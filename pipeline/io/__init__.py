"""Vendor-file readers, conditioning and the canonical measurement format."""

from pipeline.io.measurement import Measurement, read_measurement, write_measurement

__all__ = ["Measurement", "read_measurement", "write_measurement"]
