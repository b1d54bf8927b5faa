"""afofc_drake: the adaptive fuzzy output-feedback manipulator controller as Drake block diagrams."""

__version__ = "0.1.0"
