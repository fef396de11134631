"""Exceptions of the engines: all of them are caller misuse, and all subclass builtins."""


class SpecError(ValueError):
    """An invalid field of a cranktrain description or of model options.

    Parameters
    ----------
    field : str
        Path of the offending field in the JSON form, e.g. ``"geometry.rod_length_m"``.
    message : str
        What is wrong and which range is allowed.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")

    def prefixed(self, prefix: str) -> "SpecError":
        """The same error with ``prefix`` put in front of the field path."""
        joined = f"{prefix}.{self.field}" if not self.field.startswith("[") else f"{prefix}{self.field}"
        return SpecError(joined, self.message)
