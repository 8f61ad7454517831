"""The error of a scenario that cannot be built or run as configured."""


class ScenarioError(ValueError):
    """A bad scenario input (a missing file, junction or route; the lot over the streets): the message
    names the value; the CLI prints it on one line and exits with code 2."""
