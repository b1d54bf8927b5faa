"""The loop's parts, each a builder beside its own config, as in Drake's ``examples/hardware_sim``:
``plant.py`` (the plant slot, with its own friction), ``sensing.py`` (``EncoderConfig``), ``actuation.py``
(``ActuationConfig``, ``DisturbanceConfig``), ``torque_filter.py``, the reference in ``references/``, the driver in
``drivers/`` and the controller slot in ``controllers/`` (the contract, and one file per variant of
``controller:``). Every builder takes its config first and everything by keyword (``add_x(config=...,
builder=..., ...)``); every config checks itself with ``validate(context)`` (``validation.CheckContext``).
``afofc_drake.loop`` assembles them from a scenario.
"""
