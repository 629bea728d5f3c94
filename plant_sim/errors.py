"""The plant's exceptions, apart from the modules the native build compiles (``scripts/build_native.py``:
mypyc compiles no subclass of RuntimeError)."""


class PlantDiverged(RuntimeError):
    """The state became non-finite; the message holds the time and the state."""


class AutopilotLost(RuntimeError):
    """No AP_SYNC for the current step within the lockstep timeout."""
