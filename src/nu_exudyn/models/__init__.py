"""Models: the non-uniform tyre contact law (pure) and its linearisation; no Exudyn here."""
