"""The package version, in a module of its own so that code inside the package can read it without
importing the front door (``nu_exudyn/__init__``), which imports nearly everything."""
__version__ = "0.1.0"
