"""COLADA: continual robot skill and task learning via dialogue."""

__version__ = "0.1.0"
