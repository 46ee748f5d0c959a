"""The one exception type of the command line."""


class CLIError(Exception):
    """A problem with the user's input: printed as one line on stderr, exit status 2."""
