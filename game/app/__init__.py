"""The interactive app: the one place that knows every system and wires them to a window."""
