"""Quasi-static cornering check model of the design layer."""
