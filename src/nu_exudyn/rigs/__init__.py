"""Rigs: Exudyn models of test set-ups. A rig returns a Result; it never plots."""
