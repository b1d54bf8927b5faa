"""The loop split at the process boundary, run as hardware runs it: ``afofc arm`` (``arm_process``: the simulated
arm, paced by the wall clock or in lock-step with its controller) and ``afofc control`` (``control_process``: the
controller as its own 1 kHz process), over Drake's LCM messages (``lcm_common``: the buses and the inbox that judges
each command as it comes; ``lcm_wire``: messages read and written in place), the pair in one process
(``lcm_pair``), and the realtime setup with its timing histograms (``realtime``). Above the simulation runner,
whose metrics and outcomes it shares; below the results on disk.
"""
