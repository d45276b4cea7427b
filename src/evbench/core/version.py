"""The evbench version (one place; the package facade and the result stores read it here)."""

__version__ = "0.1.0"
