"""The one error type the framework raises for bad user input."""


class InputError(ValueError):
    """Bad input from the user (file, image, argument): the message names what is wrong.

    The `hri` command prints the message on one line and exits with code 2.
    """
