"""The CAN wire code: the DBC contract's codec, its end-to-end protection, the bus spec and ports.

The contract itself is data (``configs/can/auv.dbc``); this subpackage is the code that reads it
and carries its frames, shared by the autopilot, the plant node, the SIL harness and the HIL
bridge, none of which import one another.

    contract  Contract, FrameCodec: each frame compiled once to a struct (DBC_PATH)
    e2e       CRC-8 SAE J1850 and alive counters of the safety frames
    spec      one bus spec string chooses the bus everywhere (parse, open_bus)
    ports     BusPort and the ports that satisfy it: CanPort (logport: LoggingPort)
    link      LocalLink, the in-process lockstep link (a pair of BusPorts)
"""

from configs.native import enable as _native

_native(__name__, __path__)      # the compiled modules, if built and current (configs/native.py)

# the package path must be set before its modules are imported
from configs.wire.contract import DBC_PATH, Contract, ContractError, FrameCodec, e2e_errors
from configs.wire.e2e import ARM_FRAMES, FAULT_BUS, MAX_DELTA, RESYNC_FRAMES, crc8
from configs.wire.link import LocalLink
from configs.wire.logport import LoggingPort
from configs.wire.ports import BusPort, CanPort
from configs.wire.spec import ENV_VAR, FORMS, BusSpecError, default_spec, open_bus, parse

__all__ = ["ARM_FRAMES", "DBC_PATH", "ENV_VAR", "FAULT_BUS", "FORMS", "MAX_DELTA", "RESYNC_FRAMES", "BusPort",
           "BusSpecError", "CanPort", "Contract", "ContractError", "FrameCodec", "LocalLink", "LoggingPort",
           "crc8", "default_spec", "e2e_errors", "open_bus", "parse"]
