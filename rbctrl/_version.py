"""The package version, in its own module so any module may import it."""

__all__ = ["__version__"]

__version__ = "0.1.0"
