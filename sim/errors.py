"""The one error type the simulation raises for bad scene input."""


class SceneError(ValueError):
    """A bad scene file or scene argument: the message names the file, the key and the problem.

    The `hri` command prints the message on one line and exits with code 2.
    """
