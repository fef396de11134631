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

    @property
    def errors(self) -> list["SpecError"]:
        """Every error this one reports (itself alone; :class:`SpecErrors` holds several)."""
        return [self]

    def prefixed(self, prefix: str) -> "SpecError":
        """The same error with ``prefix`` put in front of the field path."""
        joined = f"{prefix}.{self.field}" if not self.field.startswith("[") else f"{prefix}{self.field}"
        return SpecError(joined, self.message)


class SpecErrors(SpecError):
    """Several invalid fields at once (each field's own range check); the first one is its field and message."""

    def __init__(self, errors: list[SpecError]):
        self._errors = list(errors)
        super().__init__(self._errors[0].field, self._errors[0].message)

    @property
    def errors(self) -> list[SpecError]:
        return list(self._errors)

    def prefixed(self, prefix: str) -> "SpecErrors":
        return SpecErrors([e.prefixed(prefix) for e in self._errors])
