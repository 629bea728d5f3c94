"""The fixed-rate autopilot: static task table, integer time, thin modes over shared controllers."""

from configs.native import enable as _native

_native(__name__, __path__)      # the compiled modules, if built and current (configs/native.py)
