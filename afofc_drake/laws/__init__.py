"""Drake-free maths of the loop: the fuzzy basis, the projection and the Lyapunov P, the robust term, the
reference's closed form, joint friction, the per-joint scale and budget, the home posture search, and their
numba kernels (``kernels`` and ``robust_kernels``: compiled twins of the numpy definitions, held to them by tests;
``controller_kernel``: both of them and the torque's assembly in one call, the fused controller's; ``kernel_cache``
loads them where a block calls them). Plain functions, tested on their own; the blocks in ``afofc_drake.systems``
only wire ports to them."""
