"""The simulated vehicle: one module per subsystem, ``plant`` joins them and steps."""

from configs.native import enable as _native

_native(__name__, __path__)      # the compiled modules, if built and current (configs/native.py)
