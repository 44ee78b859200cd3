"""The package's version, importable without the package root (``pinarm.__version__`` reads it)."""

__version__ = "0.1.0"
