"""The bottom layer: errors, units, the one YAML reader and the result protocol (usable from every layer)."""
