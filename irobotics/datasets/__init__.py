"""Vendored data sets (``data/``) and their loaders."""
