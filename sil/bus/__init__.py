"""The project's software CAN bus: a loopback broker and its python-can client plugin."""
