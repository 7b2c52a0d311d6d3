"""Errors the CLI turns into a one-line message and exit code 2."""


class InputError(ValueError):
    """Bad user input: a file, a key/field and what is wrong with it.

    ``str(err)`` is a single line ``SOURCE: FIELD: message`` so that the CLI can print it as is.
    """

    def __init__(self, source, field, message):
        self.source = str(source)
        self.field = str(field) if field is not None else ""
        self.message = str(message).replace("\n", " ")
        parts = [p for p in (self.source, self.field, self.message) if p]
        super().__init__(": ".join(parts))
