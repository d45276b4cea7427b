"""Shipped data (vehicles, cycles, tyres, charging curves, OCV curves), each with its provenance."""
