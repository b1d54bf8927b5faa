"""The loop's parts, each a builder beside its own config, as in Drake's ``examples/hardware_sim``:
``plant.py``, ``sensing.py`` (``EncoderConfig``), ``actuation.py`` (``ActuationConfig``, ``DisturbanceConfig``)
and the controller slot in ``controllers/`` (the contract, and one file per variant of ``controller:``).
``afofc_drake.loop`` assembles them from a scenario.
"""
