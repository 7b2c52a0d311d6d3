"""The pipeline: content-addressed result cache, parallel executor, progress display, nightly runs.

Kept import-free so that :mod:`nu_exudyn.studies` can use :mod:`.executor` without a cycle.
"""
