"""The exceptions of explora. Bad input (a scenario, a configuration key, a campaign file) raises
InputError, which names where the bad value sits and the rule it breaks; anything else the
engine reports raises Error."""


class Error(RuntimeError):
    """An error reported by the explora engine."""


class InputError(Error, ValueError):
    """Bad input: `file`, `line` and `column` (1-based, 0 when unknown) locate the value, `key`
    and `value` name it, `rule` says what it breaks. str() is the engine's whole message."""

    def __init__(self, message, file="", line=0, column=0, key="", value="", rule=""):
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column
        self.key = key
        self.value = value
        self.rule = rule
